// `sfrida probe`: the twin's stroke shape for one brush (width against press,
// centre-line continuity, touch-down dots, placement, speed independence,
// repeatability), each stroke painted alone on a fresh twin. Thin: parsing,
// then sim::probe_brush; the figures go to DIR/probe.json, the strokes to
// DIR/grid.png (docs/twin.md#stroke-shape).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "common/cli_common.hpp"
#include "common/commands.hpp"
#include "sfrida/calibration/stroke_probe.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/robot/brush_spec.hpp"
#include "sfrida/robot/robot_model.hpp"
#include "sfrida/stroke/brush_model.hpp"

namespace sfrida::app {
namespace {

struct ProbeCli {
  std::string brush{"round_8mm"};
  std::string out;
  std::string brush_model, robot{"xarm7"}, models, scene;
  int repeats{5};
  bool quiet{false};
};

nlohmann::json shape_json(const sim::ProbeStroke& p) {
  return {{"length_m", p.stroke.length}, {"bend_m", p.stroke.bend}, {"z", p.stroke.z},
          {"width_m", p.shape.width}, {"continuity", p.shape.continuity}, {"coverage_sum_m2", p.shape.coverage_sum},
          {"peak_coverage", p.shape.peak_coverage}, {"dots", p.shape.dots}, {"offset_m", p.shape.offset},
          {"offset_along_m", p.shape.offset_along}, {"offset_across_m", p.shape.offset_across},
          {"centerline_offset_m", p.shape.centerline_offset}};
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

void run_probe(const ProbeCli& c) {
  if (c.out.empty()) throw InputError("sfrida probe", "--out", "is required");
  if (c.repeats < 2 || c.repeats > 9) throw InputError("sfrida probe", "--repeats = " + std::to_string(c.repeats), "must be in [2, 9]");
  namespace fs = std::filesystem;
  const fs::path models = c.models.empty() ? sim::find_models_dir() : fs::path(c.models);
  const fs::path brush = fs::exists(c.brush) ? fs::path(c.brush) : models / "brushes" / (c.brush + ".json");
  const sim::BrushSpec spec = sim::read_brush_spec(brush);  // a bad file fails before any work
  sim::ProbeOptions options;
  options.brush_file = brush;
  options.repeats = c.repeats;
  options.painter.robot = c.robot;
  options.painter.models_dir = models;
  options.painter.scene_file = c.scene;
  if (!c.brush_model.empty()) options.model = planner::read_brush_model(c.brush_model);
  if (!c.quiet) options.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  const sim::ProbeReport report = sim::probe_brush(options);

  nlohmann::json j;
  j["format"] = "sfrida.probe";
  j["version"] = 1;
  j["brush"] = spec.name;
  double continuity = 0.0, width_low = 0.0, width_high = 0.0, offset_max = 0.0, centerline_offset_max = 0.0;
  int dots = 0, low = 0, high = 0;
  for (const auto& p : report.grid) {
    j["grid"].push_back(shape_json(p));
    continuity += p.shape.continuity / static_cast<double>(report.grid.size());
    dots += p.shape.dots;
    offset_max = std::max(offset_max, p.shape.offset);
    centerline_offset_max = std::max(centerline_offset_max, p.shape.centerline_offset);
    if (p.stroke.z == 0.2) width_low += p.shape.width, ++low;
    if (p.stroke.z == 0.8) width_high += p.shape.width, ++high;
  }
  double speed_worst = 0.0;
  for (std::size_t i = 0; i < report.half_speed.size(); ++i) {
    j["half_speed"].push_back(shape_json(report.half_speed[i]));
    // The grid stroke with the same parameters.
    for (const auto& g : report.grid)
      if (g.stroke.length == report.half_speed[i].stroke.length && g.stroke.bend == report.half_speed[i].stroke.bend &&
          g.stroke.z == report.half_speed[i].stroke.z)
        speed_worst = std::max(speed_worst, std::abs(report.half_speed[i].shape.coverage_sum / g.shape.coverage_sum - 1.0));
  }
  j["repeat_soft_iou"] = report.repeat_soft_iou;
  j["summary"] = {{"centerline_continuity_mean", continuity},
                  {"width_z02_mean_m", width_low / std::max(low, 1)},
                  {"width_z08_mean_m", width_high / std::max(high, 1)},
                  {"width_ratio_z08_z02", width_high / std::max(width_low, 1e-12)},
                  {"dots_total", dots},
                  {"offset_max_m", offset_max},
                  {"centerline_offset_max_m", centerline_offset_max},
                  {"half_speed_coverage_change_max", speed_worst},
                  {"repeat_soft_iou_mean", mean(report.repeat_soft_iou)},
                  {"overlap_mean_delta_e2000", report.overlap_delta_e},
                  {"overlap_texels", report.overlap_texels}};
  j["stroke_model"] = c.brush_model.empty() ? "(built-in default)" : c.brush_model;
  fs::create_directories(c.out);
  write_png(fs::path(c.out) / "grid.png", report.grid_image);
  write_png(fs::path(c.out) / "crossings.png", report.crossings_image);
  write_json_atomic(fs::path(c.out) / "probe.json", j);
  if (!c.quiet) std::printf("probe %s: %s\n", spec.name.c_str(), j["summary"].dump().c_str());
}

}  // namespace

void add_probe_command(CLI::App& app) {
  auto cli = std::make_shared<ProbeCli>();
  auto* cmd = app.add_subcommand(
      "probe",
      "The twin's stroke shape for one brush: the 27-stroke grid (lengths 20/35/50 mm x bends -10/0/+10 mm x\n"
      "press 0.2/0.5/0.8), its unbent strokes at half speed, and one stroke repeated at places 20 mm apart, each\n"
      "alone on a fresh twin, and four pairs of crossing strokes (planned vs painted colour where they overlap).\n"
      "Writes DIR/probe.json (per stroke: width, centre-line continuity, dots, offset; summary), grid.png, crossings.png.");
  cmd->add_option("--brush", cli->brush, "brush spec: a file or a name in models/brushes/")->capture_default_str();
  cmd->add_option("--out", cli->out, "output folder")->required();
  add_robot_option(cmd, cli->robot);
  add_models_option(cmd, cli->models);
  add_scene_option(cmd, cli->scene);
  cmd->add_option("--brush-model", cli->brush_model,
                  "planner stroke model the crossing strokes are compared with (default: the built-in)");
  cmd->add_option("--repeats", cli->repeats, "paintings of the repeated stroke, 20 mm apart (2-9)")->capture_default_str();
  add_quiet_flag(cmd, cli->quiet);
  cmd->callback([cli] { run_probe(*cli); });
}

}  // namespace sfrida::app
