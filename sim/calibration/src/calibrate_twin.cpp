#include "sfrida/calibration/calibrate_twin.hpp"

#include <algorithm>
#include <cmath>

#include "sfrida/calibration/calibrate.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/range.hpp"
#include "sfrida/twin/paint_mixing.hpp"
#include "sfrida/robot/robot_model.hpp"
#include "sfrida/robot/scene_layout.hpp"

namespace sfrida::sim {

Image to_image(const RgbFrame& f) {
  Image img(f.width, f.height);
  for (std::size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = f.rgb[i] / 255.0;
  return img;
}

TwinPainter::TwinPainter(const std::filesystem::path& brush_file, const planner::Plan& plan, const TwinPainterOptions& options)
    : plan_(plan), options_(options) {
  require_integer_in_range(options.photo_width, CalibrationLimits::photo_width_px, "twin painter options", "photo_width",
                           " px");
  const auto models = options.models_dir.empty() ? find_models_dir() : options.models_dir;
  TwinConfig cfg =
      make_twin_config(models, options.robot, brush_file, plan.brush, plan_well_colors(plan, 12), options.scene_file);
  if (!(plan.canvas == cfg.layout.canvas.size))
    throw InputError("calibration plan", "canvas", "differs from the scene's canvas");
  cfg.photo_width = options.photo_width;
  cfg.canvas_markers = options.markers;
  twin_ = std::make_unique<Twin>(std::move(cfg));
}

TwinPainter::~TwinPainter() = default;

void TwinPainter::paint(std::span<const planner::Stroke> strokes) {
  if (strokes.empty()) return;
  planner::Plan batch = plan_;
  batch.strokes.assign(strokes.begin(), strokes.end());
  const TwinConfig& cfg = twin_->config();
  JointVector home(cfg.robot.dof());
  for (int j = 0; j < cfg.robot.dof(); ++j) home[j] = cfg.home[static_cast<std::size_t>(j)];
  const TwinTrajectory traj = sample_for_twin(
      build_painting_routine(batch, cfg.robot, cfg.layout, cfg.brush, home, options_.routine).trajectory,
      kTwinSamplePeriod);
  TwinCallbacks callbacks;
  if (options_.segment_done) callbacks.segment_done = [&](std::size_t) { options_.segment_done(); };
  const TwinRunResult r = twin_->run(traj, 0, traj.segments.size(), next_time_, callbacks);
  next_time_ += traj.duration() + traj.dt;
  if (r.status != TwinStatus::ok)
    throw RuntimeFailure("twin: " + std::string(to_word(r.status)) + ": " + r.message);
}

Image TwinPainter::photograph() { return to_image(twin_->photograph_top()); }

std::string TwinPainter::describe() const { return "twin " + options_.robot + " " + twin_->config().brush.name; }

}  // namespace sfrida::sim
