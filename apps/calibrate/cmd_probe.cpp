// `sfrida probe`: the twin's stroke shape for one brush (width against press,
// centre-line continuity, touch-down dots, placement, speed independence,
// repeatability), each stroke painted alone on a fresh twin. Thin: parsing,
// then sim::probe_brush; the figures go to DIR/probe.json, the strokes to
// DIR/grid.png (docs/twin.md#stroke-shape).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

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
#include "sfrida/stroke/plan.hpp"

namespace sfrida::app {
namespace {

struct ProbeCli {
  std::string brush{"round_8mm"};
  std::string out;
  std::string brush_model, robot{"xarm7"}, models, scene;
  int repeats{5};
  std::string plan;          ///< --plan: probe these strokes instead of the grid
  std::vector<long long> only;  ///< --stroke: indices into the plan
  bool brush_given{false};
  bool quiet{false};
};

nlohmann::json shape_json(const sim::ProbeStroke& p) {
  return {{"x_m", p.stroke.x}, {"y_m", p.stroke.y}, {"angle_rad", p.stroke.angle},
          {"length_m", p.stroke.length}, {"bend_m", p.stroke.bend}, {"z", p.stroke.z},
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

// The plan's strokes the probe paints: all of them, or those --stroke names.
std::vector<planner::Stroke> chosen_strokes(const planner::Plan& plan, const ProbeCli& c) {
  if (c.only.empty()) {
    if (plan.strokes.empty()) throw InputError(c.plan, "strokes", "the plan has no strokes to probe");
    return plan.strokes;
  }
  std::vector<planner::Stroke> out;
  for (const long long k : c.only) {
    if (k < 0 || k >= static_cast<long long>(plan.strokes.size()))
      throw InputError("sfrida probe", "--stroke = " + std::to_string(k),
                       "is not a stroke of " + c.plan + " (it has " + std::to_string(plan.strokes.size()) +
                           ", numbered from 0)");
    out.push_back(plan.strokes[static_cast<std::size_t>(k)]);
  }
  return out;
}

// `--plan`: each chosen stroke alone on a fresh twin; probe.json lists them.
void probe_plan_strokes(const ProbeCli& c, const std::vector<planner::Stroke>& strokes,
                        const sim::ProbeOptions& options, const std::string& brush_name) {
  namespace fs = std::filesystem;
  const sim::ProbedStrokes probed = sim::probe_strokes(options, strokes);
  nlohmann::json j;
  j["format"] = "sfrida.probe";
  j["version"] = 1;
  j["brush"] = brush_name;
  j["plan"] = c.plan;
  double offset_max = 0.0, across_max = 0.0;
  for (std::size_t i = 0; i < probed.strokes.size(); ++i) {
    nlohmann::json e = shape_json(probed.strokes[i]);
    e["index"] = c.only.empty() ? static_cast<long long>(i) : c.only[i];
    j["strokes"].push_back(e);
    offset_max = std::max(offset_max, probed.strokes[i].shape.offset);
    across_max = std::max(across_max, std::abs(probed.strokes[i].shape.offset_across));
  }
  j["summary"] = {{"strokes", probed.strokes.size()}, {"offset_max_m", offset_max}, {"offset_across_max_m", across_max}};
  j["stroke_model"] = c.brush_model.empty() ? "(built-in default)" : c.brush_model;
  fs::create_directories(c.out);
  write_png(fs::path(c.out) / "strokes.png", probed.image);
  write_json_atomic(fs::path(c.out) / "probe.json", j);
  if (!c.quiet) std::printf("probe %s, %zu strokes of %s: %s\n", brush_name.c_str(), probed.strokes.size(), c.plan.c_str(),
                            j["summary"].dump().c_str());
}

void run_probe(const ProbeCli& c) {
  if (c.out.empty()) throw InputError("sfrida probe", "--out", "is required");
  if (c.repeats < 2 || c.repeats > 9) throw InputError("sfrida probe", "--repeats = " + std::to_string(c.repeats), "must be in [2, 9]");
  if (!c.only.empty() && c.plan.empty()) throw InputError("sfrida probe", "--stroke", "needs --plan FILE");
  namespace fs = std::filesystem;
  const fs::path models = c.models.empty() ? sim::find_models_dir() : fs::path(c.models);
  std::optional<planner::Plan> plan;
  if (!c.plan.empty()) plan = read_json_input(c.plan, [&] { return planner::read_plan(c.plan); });
  // With --plan and no --brush, the plan's brush paints.
  const std::string brush_arg = plan && !c.brush_given ? plan->brush : c.brush;
  const fs::path brush = fs::exists(brush_arg) ? fs::path(brush_arg) : models / "brushes" / (brush_arg + ".json");
  const sim::BrushSpec spec = sim::read_brush_spec(brush);  // a bad file fails before any work
  sim::ProbeOptions options;
  options.brush_file = brush;
  options.repeats = c.repeats;
  options.painter.robot = c.robot;
  options.painter.models_dir = models;
  options.painter.scene_file = c.scene;
  if (!c.brush_model.empty()) options.model = planner::read_brush_model(c.brush_model);
  if (!c.quiet) options.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  if (plan) {
    const std::vector<planner::Stroke> strokes = chosen_strokes(*plan, c);  // a bad index fails before any work
    probe_plan_strokes(c, strokes, options, spec.name);
    return;
  }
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
      "Writes DIR/probe.json (per stroke: width, centre-line continuity, dots, offset; summary), grid.png, crossings.png.\n"
      "With --plan FILE: that plan's strokes instead (or those --stroke names), each alone on a fresh twin where it\n"
      "lies; writes probe.json and strokes.png. Example: sfrida probe --plan runs/p/plan.json --stroke 3,330 --out DIR");
  cmd->add_option("--brush", cli->brush, "brush spec: a file or a name in models/brushes/ (with --plan: the plan's brush)")
      ->capture_default_str()
      ->each([cli](const std::string&) { cli->brush_given = true; });
  cmd->add_option("--out", cli->out, "output folder")->required();
  add_robot_option(cmd, cli->robot);
  add_models_option(cmd, cli->models);
  add_scene_option(cmd, cli->scene);
  cmd->add_option("--brush-model", cli->brush_model,
                  "planner stroke model the placement and the crossing strokes are measured against (default: the built-in)");
  cmd->add_option("--repeats", cli->repeats, "paintings of the repeated stroke, 20 mm apart (2-9)")->capture_default_str();
  cmd->add_option("--plan", cli->plan,
                  "instead of the grid: the strokes of this plan (sfrida.plan v1), each alone on a fresh twin where it "
                  "lies, measured as the grid's; writes probe.json and strokes.png");
  cmd->add_option("--stroke", cli->only, "with --plan: only these strokes (indices from 0; repeat or list: 3,330)")
      ->delimiter(',');
  add_quiet_flag(cmd, cli->quiet);
  cmd->callback([cli] { run_probe(*cli); });
}

}  // namespace sfrida::app
