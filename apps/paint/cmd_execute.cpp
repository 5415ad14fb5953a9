// `sfrida execute`: runs a plan on the MuJoCo twin and leaves a run folder
// (painted.png, canvas.png, video.mp4, scene.xml, report.json, log.txt,
// checkpoint/). `sfrida paint`: the planner of `sfrida plan` (same options,
// same code, in this process), then the execution, optionally in batches
// with re-planning on the photographed canvas, then planned vs painted.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "common/cli_common.hpp"
#include "common/commands.hpp"
#include "common/run_report.hpp"
#include "common/stop_signal.hpp"
#include "plan/plan_setup.hpp"
#include "paint/manual_run.hpp"
#include "paint/run_fingerprint.hpp"
#include "paint/twin_run.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/color_difference.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/objective/image_losses.hpp"
#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/stroke/plan.hpp"
#include "sfrida/stroke/render.hpp"
#include "sfrida/calibration/batch_painting.hpp"
#include "sfrida/calibration/calibrate_twin.hpp"
#include "sfrida/motion/painting_routine.hpp"

namespace sfrida::app {
namespace {

namespace fs = std::filesystem;

std::string describe_run(const planner::Plan& plan, const sim::TwinTrajectory& traj, TwinRun& run, const ExecuteCli& cli) {
  const sim::Twin& twin = run.twin();
  return std::to_string(plan.strokes.size()) + " strokes, " + std::to_string(traj.segments.size()) +
         " segments, robot " + cli.robot + ", brush " + twin.config().brush.name + " (simulated as " +
         std::to_string(twin.simulated_brush().bristle_count) + " x " +
         std::to_string(twin.simulated_brush().segments_per_bristle) + ")";
}

[[noreturn]] void interrupted(const ExecuteCli& cli) {
  throw RuntimeFailure("interrupted after stroke " + std::to_string(cli.stop_after - 1) +
                       " (--stop-after); resume with --resume " + cli.out);
}

/// The execution part of report.json, and the wall times (timings.json).
struct Executed {
  nlohmann::json report, timings;
};

// Runs the whole plan as one trajectory (resumable).
Executed execute_plan(const ExecuteCli& cli, const std::string& command, const planner::Plan& plan, sim::TwinConfig config,
                      const nlohmann::json& inputs) {
  // The routine first: an unreachable stroke is an input error, before any output.
  const sim::TwinTrajectory traj = routine_trajectory(cli, plan, config);
  TwinRun run(cli, command, std::move(config), static_cast<long>(plan.strokes.size()));
  run.set_fingerprint(run_fingerprint(plan, cli, run.twin(), traj));
  const std::size_t first = cli.resume.empty() ? 0 : run.resume(cli.resume, traj.segments.size());
  run.open_outputs(true);
  run.note(command + ": " + describe_run(plan, traj, run, cli));
  if (!run.run(traj, first, 0.0, true)) interrupted(cli);
  nlohmann::json report = run.finish(inputs);
  return {std::move(report), run.timings()};
}

void print_summary(const std::string& command, const Executed& run, const ExecuteCli& cli, std::size_t strokes) {
  if (cli.quiet) return;
  std::cout << command << ": " << strokes << " strokes in "
            << format_fixed(run.report["sim_time_s"].get<double>(), 1) << " s of sim time ("
            << format_fixed(run.timings["wall_time_s"].get<double>(), 1) << " s wall); wrote " << cli.out
            << "\n";
}

// report.html of `sfrida execute`: the plan through the built-in stroke model
// (execute has no other) against the canvas, and the top camera's photo.
void write_execute_report(const fs::path& out, const nlohmann::json& report, const planner::Plan& plan) {
  const Image canvas = read_image(out / "canvas.png");
  const CanvasRaster raster = CanvasRaster::with_width(plan.canvas, canvas.width);
  const Image planned = planner::StrokeRenderer(raster, planner::BrushModel{})
                            .render(plan.strokes, Image(raster.width_px, raster.height_px));
  RunReportContent page{"sfrida execute", std::nullopt, planned,
                        resize_area(canvas, raster.width_px, raster.height_px), nullptr, {}, "Photos"};
  page.figures.push_back({"painted.png", "The top camera's photo of the canvas after the run."});
  write_run_report(out, report, page);
}

void run_execute(const ExecuteCli& cli, const std::string& plan_file) {
  install_stop_handlers();
  check_execute_options(cli, "execute");
  const planner::Plan plan = planner::read_plan(plan_file);
  sim::TwinConfig config = twin_config_for(cli, plan, plan_file);
  Executed run = execute_plan(cli, "execute", plan, std::move(config), {{"plan", plan_file}});
  run.report["outputs"]["html"] = "report.html";
  write_json_atomic(fs::path(cli.out) / "timings.json", run.timings);
  write_json_atomic(fs::path(cli.out) / "report.json", run.report);
  write_execute_report(fs::path(cli.out), run.report, plan);
  print_summary("execute", run, cli, plan.strokes.size());
}

struct BatchCli {
  long long batches{1}, replan_iterations{150};
};

// The twin run as the painter of FRIDA's batch loop: each batch is its own
// routine from home to home (the arm leaves the camera's view), the video
// and the log run on across batches.
class RunPainter : public sim::CanvasPainter {
 public:
  RunPainter(TwinRun& run, const ExecuteCli& cli, const planner::Plan& plan) : run_(run), cli_(cli), plan_(plan) {}
  void paint(std::span<const planner::Stroke> strokes) override {
    if (strokes.empty()) return;
    planner::Plan batch = plan_;
    batch.strokes.assign(strokes.begin(), strokes.end());
    const sim::TwinTrajectory traj =
        routine_trajectory(cli_, batch, run_.twin().config(), static_cast<int>(next_stroke_));
    run_.note("batch of strokes " + std::to_string(next_stroke_) + ".." +
              std::to_string(next_stroke_ + strokes.size() - 1) + ": " + describe_run(batch, traj, run_, cli_));
    if (!run_.run(traj, 0, t0_, false)) interrupted(cli_);
    t0_ += traj.duration() + traj.dt;
    next_stroke_ += strokes.size();
  }
  Image photograph() override { return sim::to_image(run_.twin().photograph_top()); }
  std::string describe() const override { return "twin " + cli_.robot; }

 private:
  TwinRun& run_;
  const ExecuteCli& cli_;
  planner::Plan plan_;  // palette and canvas
  std::size_t next_stroke_{0};
  double t0_{0.0};
};

// Executes `plan` in batches, re-planning the rest after each; returns the
// report and the plan as it was finally painted.
std::pair<Executed, planner::Plan> execute_in_batches(const ExecuteCli& cli, const BatchCli& bcli, const planner::Plan& plan,
                                                   sim::TwinConfig config, const PlanSetup& setup,
                                                   const nlohmann::json& inputs) {
  TwinRun run(cli, "paint", std::move(config), static_cast<long>(plan.strokes.size()));
  run.open_outputs(false);  // a batched run re-plans as it goes: no checkpoints
  RunPainter painter(run, cli, plan);
  sim::BatchPaintingOptions options;
  options.batches = static_cast<int>(bcli.batches);
  options.replan_iterations = static_cast<int>(bcli.replan_iterations);
  const sim::BatchPaintingResult res =
      sim::paint_in_batches(painter, plan, setup.objective, setup.model, setup.options, options,
                            [&](int done, int total) {
                              run.note("batch " + std::to_string(done) + " of " + std::to_string(total) + " painted");
                            });
  nlohmann::json report = run.finish(inputs);
  auto batches = nlohmann::json::array();
  for (std::size_t k = 0; k + 1 < res.batch_starts.size(); ++k) {
    nlohmann::json b = {{"first_stroke", res.batch_starts[k]}, {"end_stroke", res.batch_starts[k + 1]}};
    if (k < res.registered.size()) {
      const std::string name = "batch" + std::to_string(k + 1) + "_registered.png";
      write_png(fs::path(cli.out) / name, res.registered[k]);
      b["registered_photo"] = name;
      b["markers_found"] = res.markers_found[k];
    }
    batches.push_back(b);
  }
  report["batches"] = {{"count", batches.size()}, {"replan_iterations", bcli.replan_iterations}, {"list", batches}};
  return {Executed{std::move(report), run.timings()}, res.executed};
}

nlohmann::json canvas_metrics(const Image& reference, const Image& canvas_at_raster) {
  double de = 0.0;
  for (int v = 0; v < reference.height; ++v)
    for (int u = 0; u < reference.width; ++u) de += ciede2000(reference.pixel(u, v), canvas_at_raster.pixel(u, v));
  de /= static_cast<double>(reference.width) * reference.height;
  return {{"ssim", planner::ssim(reference, canvas_at_raster)},
          {"l1", planner::mean_l1(reference, canvas_at_raster)},
          {"mean_delta_e2000", de}};
}

// Which stroke model the plan was made with, and whether it was calibrated
// for the brush that executes it (docs/twin.md#planning-with-the-calibrated-model).
nlohmann::json stroke_model_record(const planner::BrushModel& model, const std::string& executing_brush,
                                   const std::string& file) {
  const bool calibrated = model.calibration.has_value() && model.brush == executing_brush;
  std::string note = "planned with a stroke model calibrated for " + executing_brush;
  if (!model.calibration)
    note = "the stroke model is not calibrated (" + std::string(file.empty() ? "the built-in default" : file) +
           "): run `sfrida calibrate --brush <" + executing_brush + " spec> --out DIR` and pass --brush-model DIR/brush_model.json";
  else if (model.brush != executing_brush)
    note = "the stroke model was calibrated for " + model.brush + ", not for the executing brush " + executing_brush;
  return {{"file", file.empty() ? "(built-in default = models/brush_model.json)" : file},
          {"model_brush", model.brush},
          {"executing_brush", executing_brush},
          {"calibrated_for_brush", calibrated},
          {"note", note}};
}

void run_paint(const PlanCli& pcli, const ExecuteCli& cli, const BatchCli& bcli, const ManualCli& mcli) {
  install_stop_handlers();
  // 1. Every option and input, before any output.
  check_execute_options(cli, "paint");
  check_manual_options(mcli, bcli.batches);
  const bool manual = mcli.painter == "manual";
  if (manual && (!cli.resume.empty() || cli.stop_after > 0))
    throw InputError("sfrida paint", cli.resume.empty() ? "--stop-after" : "--resume",
                     "does not go with --painter manual (rerun the same command instead: it re-makes the batches "
                     "from the photos already taken)");
  if (bcli.batches < 1 || bcli.batches > 100)
    throw InputError("sfrida paint", "--batches = " + std::to_string(bcli.batches), "must be in [1, 100]");
  if (bcli.replan_iterations < 0 || bcli.replan_iterations > 10000)
    throw InputError("sfrida paint", "--replan-iters = " + std::to_string(bcli.replan_iterations),
                     "must be in [0, 10000]");
  if (bcli.batches > 1 && (!cli.resume.empty() || cli.stop_after > 0))
    throw InputError("sfrida paint", cli.resume.empty() ? "--stop-after" : "--resume",
                     "works with --batches 1 only (a batched run re-plans as it goes and keeps no checkpoints)");
  const PlanSetup setup = prepare_plan(pcli, "paint");
  // The robot, brush and scene files are read now, not after planning; only
  // the wells wait for the planned palette.
  planner::Plan unplanned;
  unplanned.canvas = setup.options.canvas;
  unplanned.brush = setup.options.brush;
  sim::TwinConfig config = twin_config_for(cli, unplanned, "sfrida paint");
  const nlohmann::json stroke_model = stroke_model_record(setup.model, config.brush.name, pcli.brush_model_file);
  if (!cli.quiet && !stroke_model["calibrated_for_brush"].get<bool>())
    std::fprintf(stderr, "paint: %s\n", stroke_model["note"].get<std::string>().c_str());
  // 2. The plan.
  const fs::path out = cli.out;
  ensure_output_dir(out);
  const auto planning_start = std::chrono::steady_clock::now();
  const planner::PlanResult planned = run_planner(setup, cli.quiet);
  const double planning_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - planning_start).count();
  write_plan_files(out, planned);
  const nlohmann::json inputs = {{"plan", "plan.json"}};
  config.well_colors = sim::plan_well_colors(planned.plan, config.layout.palette.wells.size());
  // 3. The execution.
  Executed run;
  planner::Plan executed = planned.plan;
  const auto started = std::chrono::steady_clock::now();
  if (manual) {
    const ManualBatchOptions options{cli.out, static_cast<int>(bcli.batches), static_cast<int>(bcli.replan_iterations),
                                     cli.quiet};
    std::tie(run.report, executed) = paint_manually(mcli, options, planned.plan, config, setup);
    run.report["inputs"] = inputs;
    run.report["inputs"]["robot"] = cli.robot;
    run.report["inputs"]["brush"] = config.brush.name;
    run.timings = {{"format", "sfrida.timings"}, {"version", 1}, {"command", "paint"},
                   {"wall_time_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()}};
    planner::write_plan(out / "executed_plan.json", executed);
    run.report["outputs"]["executed_plan"] = "executed_plan.json";
  } else if (bcli.batches == 1) {
    run = execute_plan(cli, "paint", planned.plan, std::move(config), inputs);
  } else {
    std::tie(run, executed) = execute_in_batches(cli, bcli, planned.plan, std::move(config), setup, inputs);
    planner::write_plan(out / "executed_plan.json", executed);
    run.report["outputs"]["executed_plan"] = "executed_plan.json";
  }
  nlohmann::json& report = run.report;
  run.timings["plan"] = {{"read_inputs_s", setup.read_seconds}, {"optimize_s", planning_seconds}};
  report["plan_report"] = plan_report(pcli, setup, planned);
  report["stroke_model"] = stroke_model;
  // 4. What was painted against what was planned (and the target), at the planner's raster.
  const Image painted = resize_area(read_image(out / "canvas.png"), planned.planned.width, planned.planned.height);
  nlohmann::json metrics = {{"planned_vs_canvas", canvas_metrics(planned.planned, painted)}};
  if (bcli.batches > 1 || manual) {
    const Image replanned = planner::StrokeRenderer(setup.raster, setup.model).render(executed.strokes, setup.background);
    write_png(out / "executed.png", replanned);
    report["outputs"]["executed"] = "executed.png";
    metrics["executed_vs_canvas"] = canvas_metrics(replanned, painted);
  }
  if (setup.target) metrics["canvas_vs_target"] = canvas_metrics(*setup.target, painted);
  // One picture to look at: [target |] planned | canvas, at the planner's raster.
  std::vector<const Image*> panels;
  if (setup.target) panels.push_back(&*setup.target);
  panels.push_back(&planned.planned);
  panels.push_back(&painted);
  constexpr int kPanelGap = 8;  // [px] of white between the panels
  write_png(out / "comparison.png", tile_images(panels, static_cast<int>(panels.size()), kPanelGap));
  report["outputs"]["comparison"] = "comparison.png";
  report["metrics"] = metrics;
  report["outputs"]["plan"] = "plan.json";
  report["outputs"]["planned"] = "planned.png";
  report["outputs"]["html"] = "report.html";
  write_json_atomic(out / "timings.json", run.timings);
  write_json_atomic(out / "report.json", report);
  RunReportContent page{"sfrida paint", setup.target, planned.planned, painted, &setup.guidance, {}, "Photos"};
  page.figures.push_back({"painted.png", manual ? "The last photo of the canvas, as taken."
                                                : "The top camera's photo of the canvas after the run."});
  // The photos re-planned on; a manual run also photographed the canvas after its last batch.
  const std::size_t registered =
      manual ? report["batches"]["count"].get<std::size_t>() : static_cast<std::size_t>(bcli.batches) - 1;
  for (std::size_t k = 1; k <= registered; ++k)
    page.figures.push_back({"batch" + std::to_string(k) + "_registered.png",
                            "The photo after batch " + std::to_string(k) + ", registered onto the planner's raster (what the re-plan saw)."});
  write_run_report(out, report, page);
  if (manual) {
    if (!cli.quiet)
      std::cout << "paint: " << executed.strokes.size() << " strokes painted by hand in " << bcli.batches
                << " batches; wrote " << cli.out << "\n";
  } else {
    print_summary("paint", run, cli, executed.strokes.size());
  }
  if (!cli.quiet) {
    std::cout << "paint: planned vs painted: SSIM "
              << format_fixed(metrics["planned_vs_canvas"]["ssim"].get<double>(), 3) << ", mean dE2000 "
              << format_fixed(metrics["planned_vs_canvas"]["mean_delta_e2000"].get<double>(), 2);
    if (setup.target)
      std::cout << "; painted vs target: SSIM "
                << format_fixed(metrics["canvas_vs_target"]["ssim"].get<double>(), 3);
    std::cout << "\n";
  }
}

}  // namespace

void add_execute_command(CLI::App& app) {
  auto cli = std::make_shared<ExecuteCli>();
  auto plan_file = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand(
      "execute",
      "Execute a plan on the MuJoCo twin (xArm + compliant brush, contact-driven paint, OSMesa\n"
      "rendering). Writes DIR/painted.png (top-camera photo), canvas.png (the paint buffer),\n"
      "video.mp4, scene.xml, report.json, log.txt and checkpoint/.");
  cmd->add_option("--plan", *plan_file, "plan file (sfrida.plan v1)")->required();
  cmd->add_option("--out", cli->out, "output folder (created)")->required();
  add_execute_options(cmd, *cli);
  cmd->callback([cli, plan_file] { run_execute(*cli, *plan_file); });

  auto ecli = std::make_shared<ExecuteCli>();
  auto bcli = std::make_shared<BatchCli>();
  auto* paint = app.add_subcommand(
      "paint",
      "Plan and execute: the planner of `sfrida plan` (same options: --target, --strokes, --iters,\n"
      "--seed, --brush-model, the guidance options such as --audio ...), then the execution on the\n"
      "twin, then planned.png against the canvas (SSIM, L1, mean CIEDE2000; and the canvas against\n"
      "--target). --batches B paints in B batches and after each re-plans the remaining strokes on\n"
      "the registered top-camera photo (FRIDA's loop). --painter manual: a person or a real robot paints\n"
      "each batch from DIR/batchK_trajectory.json and photographs the canvas (photo_00.png blank, then\n"
      "photo_KK.png after batch K, in DIR or --photos); each photo is registered and the rest re-planned on it.\n"
      "Example: sfrida paint --audio assets/sounds/thunder.wav --out runs/thunder --strokes 30 --iters 100");
  paint->add_option("--out", ecli->out, "output folder (created)")->required();
  auto pcli = add_plan_options(paint);
  add_execute_options(paint, *ecli);
  paint->add_option("--batches", bcli->batches, "execute in B batches, re-planning the rest after each, 1..100")
      ->capture_default_str();
  paint->add_option("--replan-iters", bcli->replan_iterations, "optimization iterations of each re-plan")
      ->capture_default_str();
  auto mcli = std::make_shared<ManualCli>();
  add_manual_options(paint, *mcli);
  paint->callback([pcli, ecli, bcli, mcli] { run_paint(*pcli, *ecli, *bcli, *mcli); });
}

}  // namespace sfrida::app
