#pragma once
/// The MuJoCo twin as a CanvasPainter: batches of strokes executed by the
/// painting routine on one persistent twin, photographed by its top camera.
/// The corner markers are printed on the canvas's ground (TwinConfig::
/// canvas_markers), so its photos register like a real camera's.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "sfrida/stroke/plan.hpp"
#include "sfrida/robot/brush_spec.hpp"
#include "sfrida/calibration/calibrate_painter.hpp"
#include "sfrida/capture/markers.hpp"
#include "sfrida/twin/paint_buffer.hpp"
#include "sfrida/twin/twin.hpp"
#include "sfrida/motion/painting_routine.hpp"

namespace sfrida::sim {

/// Converts a twin frame to a planner image.
Image to_image(const RgbFrame& frame);

struct TwinPainterOptions {
  std::string robot{"xarm7"};           ///< "xarm7" or "xarm6"
  std::filesystem::path models_dir{};   ///< empty: find_models_dir()
  std::filesystem::path scene_file{};   ///< empty: models_dir/scene.json
  PaintingRoutineOptions routine{.motion = Motion::cartesian_min_jerk};
  MarkerLayout markers{};
  int photo_width{1000};                ///< top camera photo width [px]
  /// Called after each segment (dip, stroke, clean, travel) of a batch; a
  /// caller that throws from it abandons the batch (e.g. a stop request).
  std::function<void()> segment_done{};
};

class TwinPainter : public CanvasPainter {
 public:
  /// Builds the standard twin (make_twin_config: models/<robot>.urdf,
  /// models/scene.json) with the brush spec `brush_file` and the wells of
  /// `plan`'s palette. Throws InputError for bad models, RuntimeFailure when MuJoCo fails.
  TwinPainter(const std::filesystem::path& brush_file, const planner::Plan& plan, const TwinPainterOptions& options = {});
  ~TwinPainter() override;
  /// Runs the routine for these strokes; throws RuntimeFailure when the twin
  /// reports a problem (arm contact, no contact, instability).
  void paint(std::span<const planner::Stroke> strokes) override;
  Image photograph() override;
  std::string describe() const override;
  Twin& twin() { return *twin_; }

 private:
  planner::Plan plan_;  // palette and canvas for the routine
  TwinPainterOptions options_;
  std::unique_ptr<Twin> twin_;
  double next_time_{};  // sim time of the next batch
};

}  // namespace sfrida::sim
