// `sfrida calibrate`: Real2Sim2Real calibration of the planner's stroke model
// for one brush. Thin: parsing, then the sim library (calibrate.hpp).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "common/cli_common.hpp"
#include "common/commands.hpp"
#include "common/provenance.hpp"
#include "common/run_report.hpp"
#include "common/stop_signal.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/range.hpp"
#include "sfrida/stroke/plan.hpp"
#include "sfrida/stroke/render.hpp"
#include "sfrida/report/html_page.hpp"
#include "sfrida/robot/brush_spec.hpp"
#include "sfrida/calibration/calibrate.hpp"
#include "sfrida/calibration/calibrate_strokes.hpp"
#include "sfrida/calibration/calibrate_twin.hpp"
#include "sfrida/calibration/photo_painter.hpp"
#include "sfrida/capture/registration.hpp"
#include "sfrida/robot/robot_model.hpp"

namespace sfrida::app {
namespace {

namespace fs = std::filesystem;
using sim::CalibrationGrid;

/// The generated set's axes: --grid-size, or the values of --lengths/--bends/--depths.
struct GridCli {
  std::string grid_size{"4x3x4"};
  std::vector<double> lengths_mm, bends_mm, depths;
};

struct CalibrateCli {
  std::string brush, out, robot{"xarm7"}, models, set, initial_model, painter{"twin"}, truth_model, write_set, photos,
      scene, fit_loss{"l2"};
  GridCli grid;
  long long batch{16}, width{512}, iterations{30}, photo_width{1000}, model_version{2};
  double heldout{0.25};
  std::uint64_t seed{1};
  bool quiet{false};
};

[[noreturn]] void bad(const std::string& option, const std::string& value, const std::string& reason) {
  throw InputError("sfrida calibrate", option + " = " + value, reason);
}

/// "LxBxZ": how many lengths, bends and depths (the values: calibration_grid_of_size).
CalibrationGrid grid_from_size(const std::string& text) {
  using L = sim::CalibrationGridLimits;
  int lengths = 0, bends = 0, depths = 0;
  char x1 = 0, x2 = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c%d", &lengths, &x1, &bends, &x2, &depths) != 5 || x1 != 'x' || x2 != 'x' ||
      !L::lengths.contains(lengths) || !L::bends.contains(bends) || !L::depths.contains(depths))
    bad("--grid-size", text,
        "must be LxBxZ with " + L::lengths.help() + " lengths, " + L::bends.help() + " bends, " + L::depths.help() +
            " depths (e.g. 4x3x4)");
  return sim::calibration_grid_of_size(lengths, bends, depths);
}

/// The calibration stroke set: --set's plan file, else the generated grid of
/// --grid-size with the axes given by --lengths, --bends or --depths in place
/// of its own (make_calibration_plan checks each stroke and the layout).
planner::Plan calibration_set(const std::string& set, const GridCli& grid) {
  const bool values_given = !grid.lengths_mm.empty() || !grid.bends_mm.empty() || !grid.depths.empty();
  if (!set.empty()) {
    if (values_given) bad("--set", set, "goes without --lengths, --bends and --depths (they make a generated set)");
    return planner::read_plan(set);
  }
  CalibrationGrid g = grid_from_size(grid.grid_size);
  const auto metres = [](const std::vector<double>& mm) {
    std::vector<double> m;
    for (double v : mm) m.push_back(v * 1e-3);
    return m;
  };
  if (!grid.lengths_mm.empty()) g.lengths = metres(grid.lengths_mm);
  if (!grid.bends_mm.empty()) g.bends = metres(grid.bends_mm);
  if (!grid.depths.empty()) g.depths = grid.depths;
  return sim::make_calibration_plan(g);
}

// report.html of a calibration: the set through the fitted model against the
// last registered photo, the fit's plots, the photos (docs/report.md).
void write_calibrate_report(const fs::path& out, const sim::CalibrationRun& run) {
  const Image blank(run.data.raster.width_px, run.data.raster.height_px);
  const Image fitted = planner::StrokeRenderer(run.data.raster, run.fit.model, planner::RenderOptions{1})
                           .render(run.plan.strokes, blank);
  std::optional<Image> canvas;
  if (!run.registered.empty())
    canvas = resize_area(run.registered.back(), blank.width, blank.height);
  RunReportContent page{"sfrida calibrate", std::nullopt, fitted, canvas, nullptr, {}, "Calibration plots"};
  page.figures = {{"width_vs_depth.png", "Stroke width against press depth: measured cut-outs, the model before and after the fit."},
                  {"heldout_error.png", "Held-out strokes: IoU before and after the fit."},
                  {"planned_default.png", "The calibration set through the model before the fit."},
                  {"planned_fitted.png", "The calibration set through the fitted model."}};
  write_run_report(out, sim::calibration_report(run), page);
}

// docs/reliability.md#signals: calibrate keeps no checkpoint; a stop ends
// it before it writes its outputs, and the rerun starts afresh.
void stop_if_asked(const std::string& where) { throw_if_stopped(where + "; nothing written: rerun the same command"); }

// The photos of a real robot's run (docs/calibration.md#photos-of-a-real-canvas):
// photo_00 of the blank canvas, then one after every --batch strokes. Each is
// read and registered now, so that a missing or unregistrable photo is an
// error before the output folder exists.
std::unique_ptr<sim::CanvasPainter> photo_painter(const CalibrateCli& c, const planner::Plan& plan) {
  if (c.photos.empty())
    bad("--photos", "\"\"", "is required with --painter photos (the folder of photo_00.png, photo_01.png, ...)");
  if (!fs::is_directory(c.photos)) bad("--photos", c.photos, "is not a folder");
  const std::size_t n = plan.strokes.size(), batch = static_cast<std::size_t>(c.batch);
  const int batches = static_cast<int>((n + batch - 1) / batch);
  const std::string need = "with --batch " + std::to_string(c.batch) + " the set's " + std::to_string(n) +
                           " strokes need " + sim::photo_name(0) + " (the blank canvas) to " +
                           sim::photo_name(batches) + ", one after every " + std::to_string(c.batch) +
                           " strokes; for a set painted in one go (two photos) pass --batch " + std::to_string(n);
  sim::PhotoFolder check(c.photos, {.missing_hint = [&](int) { return need; }});
  for (int k = 0; k <= batches; ++k) {
    const Image photo = check.next();
    (void)sim::estimate_registration(photo, plan.canvas, {}, check.path_of(k).string());
  }
  if (check.has(batches + 1)) throw InputError(check.path_of(batches + 1).string(), "", "one photo too many: " + need);
  return std::make_unique<sim::PhotoPainter>(sim::PhotoFolder(c.photos));
}

void run_calibrate(const CalibrateCli& c, const CLI::App& cmd) {
  using namespace sfrida::sim;
  install_stop_handlers();
  using L = CalibrationLimits;
  const std::string who = "sfrida calibrate";
  require_integer_in_range(c.batch, L::batch_size, who, "--batch");
  require_integer_in_range(c.width, L::width_px, who, "--width");
  require_integer_in_range(c.iterations, L::iterations, who, "--iters");
  require_in_range(c.heldout, L::heldout_fraction, who, "--heldout");
  require_integer_in_range(c.photo_width, L::photo_width_px, who, "--photo-width");
  const fs::path models = c.models.empty() ? find_models_dir() : fs::path(c.models);

  planner::Plan plan = calibration_set(c.set, c.grid);
  if (!c.write_set.empty()) {  // the old spelling of `sfrida calibration-set`
    planner::write_plan(c.write_set, plan);
    return;
  }
  // Empty values can still come from a config file (brush="").
  if (c.brush.empty()) bad("--brush", "\"\"", "must name a brush spec file");
  if (c.out.empty()) bad("--out", "\"\"", "must name an output folder");
  if (c.painter != "photos" && !c.photos.empty()) bad("--photos", c.photos, "goes with --painter photos only");
  if (c.painter != "twin" && !c.scene.empty()) bad("--scene", c.scene, "goes with --painter twin only");
  const BrushSpec spec = read_brush_spec(c.brush);
  plan.brush = spec.name;
  planner::BrushModel initial;
  if (!c.initial_model.empty()) initial = planner::read_brush_model(c.initial_model);
  else if (fs::exists(models / "brush_model.json")) initial = planner::read_brush_model(models / "brush_model.json");
  initial.brush = spec.name;
  initial.calibration.reset();

  std::unique_ptr<CanvasPainter> painter;
  if (c.painter == "twin") {
    TwinPainterOptions o;
    o.robot = c.robot;
    o.models_dir = models;
    o.scene_file = c.scene;
    o.photo_width = static_cast<int>(c.photo_width);
    o.segment_done = [] { stop_if_asked("in a batch of strokes"); };
    painter = std::make_unique<TwinPainter>(c.brush, plan, o);
  } else if (c.painter == "model") {
    if (c.truth_model.empty()) bad("--truth-model", "", "is required with --painter model");
    planner::BrushModel truth = planner::read_brush_model(c.truth_model);
    PinholeCamera cam;  // slightly off-centre and tilted, as a real camera
    cam.centre_C = {0.15, 0.085, 0.36};
    cam.width = static_cast<int>(c.photo_width);
    cam.height = static_cast<int>(c.photo_width * 4 / 5);
    cam.focal_px = 0.9 * c.photo_width;
    constexpr int kTextureWidthPx = 1016;  // the model painter's canvas texture
    constexpr double kPhotoNoise = 0.01;   // of the simulated photograph
    painter = std::make_unique<ModelPainter>(plan.canvas, truth, cam, kTextureWidthPx, kPhotoNoise, c.seed);
  } else if (c.painter == "photos") {
    painter = photo_painter(c, plan);
  } else {
    bad("--painter", c.painter, "must be twin, model or photos");
  }
  std::vector<fs::path> read_files;
  if (c.painter == "twin")
    read_files = {robot_urdf_path(models, c.robot), c.scene.empty() ? models / "scene.json" : fs::path(c.scene)};
  if (c.initial_model.empty()) read_files.push_back(models / "brush_model.json");
  const nlohmann::json provenance = run_provenance(cmd, read_files);
  ensure_output_dir(c.out);

  CalibrationOptions opt;
  opt.width_px = static_cast<int>(c.width);
  opt.batch_size = static_cast<int>(c.batch);
  opt.fit.max_iterations = static_cast<int>(c.iterations);
  opt.fit.heldout_fraction = c.heldout;
  opt.fit.loss = c.fit_loss == "l2" ? sim::FitLoss::l2 : sim::FitLoss::robust;
  opt.fit.model_version = static_cast<int>(c.model_version);
  opt.fit.seed = c.seed;
  opt.failed_photo = fs::path(c.out) / "unregistered_photo.png";
  ProgressBar paint_bar("paint", static_cast<long>(plan.strokes.size()), progress_wanted(c.quiet));
  CalibrationRun run = run_calibration(*painter, plan, initial, opt, [&](const std::string& stage, int done, int total) {
    if (stage == "paint") paint_bar.update(done);
    else paint_bar.finish();
    stop_if_asked(stage == "paint" ? "after " + std::to_string(done) + " of " + std::to_string(total) + " strokes"
                  : done == 0    ? "before the fit"
                                 : "after the fit");
  });
  if (c.painter == "twin") {
    run.brush = spec;
    run.drag_trail = fit_drag_trail(run.data, spec);
  }
  stop_if_asked("before writing the outputs");
  // A stop from here on lets the writes finish (they take a moment); brush_model.json comes last.
  write_calibration_outputs(c.out, run, {{"provenance", provenance}});
  write_run_config(c.out, cmd);
  write_calibrate_report(c.out, run);
  if (!c.quiet && run.drag_trail)
    std::printf("drag trail scale %.3f -> %.3f (paint %.2f mm ahead of the plan on average); %s/brush.json\n",
                run.drag_trail->used_scale, run.drag_trail->fitted_scale, run.drag_trail->mean_along * 1e3,
                c.out.c_str());
  if (!c.quiet)
    std::printf("held-out mean IoU %.3f -> %.3f, soft IoU %.3f -> %.3f, SSIM %.3f -> %.3f (%zu fitted, %zu held out); "
                "%s/brush_model.json\n",
                run.fit.mean_iou_before, run.fit.mean_iou_after, run.fit.mean_soft_iou_before, run.fit.mean_soft_iou_after,
                run.fit.mean_ssim_before, run.fit.mean_ssim_after,
                run.fit.fit.size(), run.fit.heldout.size(), c.out.c_str());
  if (!c.quiet)
    std::printf("held-out placement (paint's centroid to the model's): mean %.2f -> %.2f mm, largest %.2f mm\n",
                run.fit.mean_offset_before * 1e3, run.fit.mean_offset_after * 1e3, run.fit.max_offset_after * 1e3);
}

/// --set, --grid-size, --lengths, --bends, --depths: the stroke set, shared
/// by calibrate and calibration-set.
void add_set_options(CLI::App* cmd, std::string& set, GridCli& grid) {
  using G = sim::CalibrationGridLimits;
  cmd->add_option("--set", set, "calibration stroke set (a plan file, e.g. assets/calibration/grid48.json)");
  cmd->add_option("--grid-size", grid.grid_size,
                  "generated set when no --set: lengths x bends x depths, " + G::lengths.help() + " x " +
                      G::bends.help() + " x " + G::depths.help() +
                      ", spread over lengths 15..45 mm, bends -6..6 mm, depths 0.2..0.95")
      ->capture_default_str();
  cmd->add_option("--lengths", grid.lengths_mm, "generated set: these stroke lengths [mm] instead (e.g. 12,30,50,70)")
      ->delimiter(',');
  cmd->add_option("--bends", grid.bends_mm, "generated set: these bends [mm] instead (|bend| <= length, <= 30)")
      ->delimiter(',');
  cmd->add_option("--depths", grid.depths, "generated set: these press depths instead (0.1..0.99)")->delimiter(',');
}

struct CalibrationSetCli {
  std::string out, set;
  GridCli grid;
  bool quiet{false};
};

void run_calibration_set(const CalibrationSetCli& c) {
  const planner::Plan plan = calibration_set(c.set, c.grid);
  planner::write_plan(c.out, plan);
  if (!c.quiet)
    std::printf("calibration set: %zu strokes; %s (its trajectory: sfrida trajectory --plan %s)\n", plan.strokes.size(),
                c.out.c_str(), c.out.c_str());
}

void add_calibration_set_command(CLI::App& app) {
  auto c = std::make_shared<CalibrationSetCli>();
  auto* cmd = app.add_subcommand(
      "calibration-set",
      "Write the calibration stroke set (a plan file) that `sfrida calibrate` paints: what a real robot\n"
      "paints for `calibrate --painter photos` (its joint trajectory: sfrida trajectory --plan SET).");
  cmd->add_option("--out", c->out, "plan file to write (sfrida.plan v1)")->required();
  add_set_options(cmd, c->set, c->grid);
  add_quiet_flag(cmd, c->quiet);
  cmd->callback([c] { run_calibration_set(*c); });
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto cal = std::make_shared<CalibrateCli>();
  auto* cmd = app.add_subcommand(
      "calibrate",
      "Real2Sim2Real: paint the calibration stroke set on the twin, photograph and register the canvas,\n"
      "cut the strokes out, fit the stroke model (brush_model.json) and score it on held-out strokes.\n"
      "A real robot: paint the set of `sfrida calibration-set` (its trajectory: sfrida trajectory --plan SET),\n"
      "photograph the canvas with the printed markers (sfrida markers) and pass --painter photos --photos DIR.\n"
      "Writes DIR/brush_model.json, report.json, plan.json, photos/, width_vs_depth.png, heldout_error.png.");
  auto* brush = cmd->add_option("--brush", cal->brush, "brush spec file (sfrida.brush v1, e.g. models/brushes/NAME.json)")
                    ->required();
  auto* out = cmd->add_option("--out", cal->out, "output folder")->required();
  // --write-set FILE: the old spelling of calibration-set, hidden, kept for
  // scripts. Its callback runs before CLI11 checks the required options, so
  // it alone may go without --brush and --out.
  cmd->add_option("--write-set")
      ->description("deprecated: use sfrida calibration-set --out FILE")
      ->type_name("FILE")
      ->group("")
      ->each([cal, brush, out](const std::string& file) {
        cal->write_set = file;
        brush->required(false);
        out->required(false);
      });
  add_robot_option(cmd, cal->robot);
  add_models_option(cmd, cal->models);
  add_scene_option(cmd, cal->scene);
  add_set_options(cmd, cal->set, cal->grid);
  using L = sim::CalibrationLimits;
  cmd->add_option("--batch", cal->batch, "strokes painted between two photos, " + L::batch_size.help())
      ->capture_default_str();
  cmd->add_option("--width", cal->width, "raster width of registration and fit [px], " + L::width_px.help())
      ->capture_default_str();
  cmd->add_option("--photo-width", cal->photo_width, "top camera photo width [px], " + L::photo_width_px.help())
      ->capture_default_str();
  auto* iters = cmd->add_option("--iters", cal->iterations, "Levenberg-Marquardt iterations, " + L::iterations.help())
                    ->capture_default_str();
  add_deprecated_alias(cmd, "--iterations", iters, cal->iterations);
  cmd->add_option("--heldout", cal->heldout, "share of strokes held out of the fit, " + L::heldout_fraction.help())
      ->capture_default_str();
  cmd->add_option("--fit-loss", cal->fit_loss,
                  "what the fit minimises over the RGB differences: l2 (squares: the model that paints "
                  "best) or robust (smooth L1: sharper edges, higher held-out soft IoU)")
      ->check(CLI::IsMember({"robust", "l2"}))
      ->capture_default_str();
  cmd->add_option("--model-version", cal->model_version,
                  "stroke model form fitted: 2 (13 parameters: the model that paints best) or 3 (18: adds "
                  "touch-down/lift-off tapers and the tuft's drag; higher held-out soft IoU on single strokes)")
      ->check(CLI::IsMember({2LL, 3LL}))
      ->capture_default_str();
  cmd->add_option("--seed", cal->seed, "picks the held-out strokes")->capture_default_str();
  cmd->add_option("--initial-model", cal->initial_model, "model before the fit (default: MODELS/brush_model.json)");
  cmd->add_option("--painter", cal->painter,
                  "twin (MuJoCo), model (renderer with --truth-model, a dry run) or photos (a real robot's "
                  "canvas: --photos)")
      ->capture_default_str();
  cmd->add_option("--photos", cal->photos,
                  "with --painter photos: folder of photo_00.png (the blank canvas), photo_01.png, ... one after "
                  "every --batch strokes of the set (.jpg too)");
  cmd->add_option("--truth-model", cal->truth_model, "brush_model.json the model painter paints with");
  add_quiet_flag(cmd, cal->quiet);
  cmd->callback([cal, cmd] { run_calibrate(*cal, *cmd); });
  add_calibration_set_command(app);
}

}  // namespace sfrida::app
