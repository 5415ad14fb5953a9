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
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/canvas_metrics.hpp"
#include "common/cli_common.hpp"
#include "common/commands.hpp"
#include "common/provenance.hpp"
#include "common/run_report.hpp"
#include "common/stop_signal.hpp"
#include "plan/plan_setup.hpp"
#include "paint/batch_checkpoint.hpp"
#include "paint/manual_run.hpp"
#include "paint/run_fingerprint.hpp"
#include "paint/twin_run.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/range.hpp"
#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/stroke/plan.hpp"
#include "sfrida/stroke/render.hpp"
#include "sfrida/calibration/batch_painting.hpp"
#include "sfrida/calibration/calibrate_twin.hpp"
#include "sfrida/motion/painting_routine.hpp"
#include "sfrida/robot/robot_model.hpp"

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

// The model files the twin reads that no option names (docs/reliability.md#provenance).
std::vector<fs::path> model_files_read(const ExecuteCli& cli, const std::string& plan_brush) {
  const fs::path models = models_dir_of(cli);
  std::vector<fs::path> files = {sim::robot_urdf_path(models, cli.robot), scene_file_of(cli)};
  if (cli.brush.empty()) files.push_back(models / "brushes" / (plan_brush + ".json"));
  return files;
}

[[noreturn]] void interrupted(const ExecuteCli& cli) {
  throw RuntimeFailure("interrupted after stroke " + std::to_string(cli.stop_after - 1) +
                       " (--stop-after); resume with --resume " + cli.out);
}

/// The execution part of report.json, and the wall times (timings.json).
struct Executed {
  nlohmann::json report, timings;
};

/// Called once a --resume checkpoint has been accepted (or none was asked
/// for), before the run writes anything: what the command writes first.
using BeforeOutputs = std::function<void()>;

// Runs the whole plan as one trajectory (resumable).
Executed execute_plan(const ExecuteCli& cli, const std::string& command, const planner::Plan& plan, sim::TwinConfig config,
                      const nlohmann::json& inputs, const BeforeOutputs& before_outputs = {}) {
  // The routine first: an unreachable stroke is an input error, before any output.
  const sim::TwinTrajectory traj = routine_trajectory(cli, plan, config);
  TwinRun run(cli, command, std::move(config), static_cast<long>(plan.strokes.size()));
  run.set_fingerprint(run_fingerprint(plan, cli, run.twin(), traj));
  const std::size_t first = cli.resume.empty() ? 0 : run.next_segment(run.resume(cli.resume), traj.segments.size());
  if (before_outputs) before_outputs();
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

void run_execute(const ExecuteCli& cli, const std::string& plan_file, const CLI::App& cmd) {
  install_stop_handlers();
  check_execute_options(cli, "execute");
  const planner::Plan plan = planner::read_plan(plan_file);
  sim::TwinConfig config = twin_config_for(cli, plan, plan_file);
  const nlohmann::json provenance = run_provenance(cmd, model_files_read(cli, plan.brush));
  Executed run = execute_plan(cli, "execute", plan, std::move(config), {{"plan", plan_file}});
  run.report["outputs"]["html"] = "report.html";
  run.report["outputs"]["config"] = "config.toml";
  run.report["provenance"] = provenance;
  write_json_atomic(fs::path(cli.out) / "timings.json", run.timings);
  write_json_atomic(fs::path(cli.out) / "report.json", run.report);
  write_run_config(cli.out, cmd);
  write_execute_report(fs::path(cli.out), run.report, plan);
  print_summary("execute", run, cli, plan.strokes.size());
}

/// --replan-iters' default: each re-plan takes the first plan's --iters. A
/// re-plan starts from the strokes planned so far, but it must undo what the
/// painting got wrong: 150 (FRIDA's figure after its 1500-iteration plan)
/// gave a 400-stroke batched sunset no gain over the open loop
/// (docs/calibration.md#batch-painting-re-planning).
constexpr long long kReplanAsPlanned = -1;

struct BatchCli {
  long long batches{1}, replan_iterations{kReplanAsPlanned};
};

// The twin run as the painter of FRIDA's batch loop: each batch is its own
// routine from home to home (the arm leaves the camera's view), the video
// and the log run on across batches. Every checkpoint written during a
// batch carries the loop's state at its start (docs/reliability.md#batched-runs).
class RunPainter : public sim::CanvasPainter {
 public:
  RunPainter(TwinRun& run, const ExecuteCli& cli, const planner::Plan& plan) : run_(run), cli_(cli), plan_(plan) {}
  /// The batch loop is about to paint the batch of `state`.
  void batch_starting(const sim::BatchPaintingState& state) {
    run_.set_checkpoint_extra({{"batch", to_json(BatchCheckpoint{state, t0_, next_stroke_})}});
  }
  /// Goes on from a checkpoint: the next paint() is the checkpoint's batch, from `segment`.
  void resume_at(const BatchCheckpoint& where, std::size_t segment) {
    t0_ = where.t0;
    next_stroke_ = where.first_stroke;
    first_segment_ = segment;
  }
  void paint(std::span<const planner::Stroke> strokes) override {
    if (strokes.empty()) return;
    const planner::Plan batch = batch_plan(plan_, strokes);
    const sim::TwinTrajectory traj = routine_trajectory(cli_, batch, run_.twin().config(), static_cast<int>(next_stroke_));
    if (first_segment_ > traj.segments.size())
      throw InputError((fs::path(cli_.resume) / "checkpoint" / "state.bin").string(), "next_segment",
                       "beyond the batch");
    if (first_segment_ == 0)
      run_.note("batch of strokes " + std::to_string(next_stroke_) + ".." +
                std::to_string(next_stroke_ + strokes.size() - 1) + ": " + describe_run(batch, traj, run_, cli_));
    if (!run_.run(traj, first_segment_, t0_, true)) interrupted(cli_);
    first_segment_ = 0;
    last_segments_ = traj.segments.size();
    t0_ += traj.duration() + traj.dt;
    next_stroke_ += strokes.size();
  }
  Image photograph() override { return sim::to_image(run_.twin().photograph_top()); }
  std::string describe() const override { return "twin " + cli_.robot; }
  /// Segments of the batch painted last (a checkpoint between batches goes on after them).
  std::size_t last_segments() const { return last_segments_; }
  /// `strokes` with `plan`'s palette and canvas: what one batch's routine paints.
  static planner::Plan batch_plan(const planner::Plan& plan, std::span<const planner::Stroke> strokes) {
    planner::Plan batch = plan;
    batch.strokes.assign(strokes.begin(), strokes.end());
    return batch;
  }

 private:
  TwinRun& run_;
  const ExecuteCli& cli_;
  planner::Plan plan_;  // palette and canvas
  std::size_t next_stroke_{0};
  std::size_t first_segment_{0};
  std::size_t last_segments_{0};
  double t0_{0.0};
};

// The loop's state of a --resume checkpoint of a batched run, checked against the plan.
BatchCheckpoint batch_resume_point(const nlohmann::json& where, const planner::Plan& plan, int batches,
                                   const std::string& file) {
  BatchCheckpoint c = batch_checkpoint_from_json(where.value("batch", nlohmann::json()), plan, file);
  const auto starts = sim::batch_starts(plan.strokes.size(), batches);
  const int B = static_cast<int>(starts.size()) - 1;
  if (c.state.batch < 0 || c.state.batch >= B || c.state.markers_found.size() != static_cast<std::size_t>(c.state.batch) ||
      c.first_stroke != starts[static_cast<std::size_t>(c.state.batch)])
    throw InputError(file, "batch", "does not match the plan's batches");
  return c;
}

// Executes `plan` in batches, re-planning the rest after each, with a
// checkpoint at the start of each batch after the first (and every
// --checkpoint-every strokes, and on SIGINT/SIGTERM), resumable; returns the
// report and the plan as it was finally painted.
std::pair<Executed, planner::Plan> execute_in_batches(const ExecuteCli& cli, const BatchCli& bcli, const planner::Plan& plan,
                                                   sim::TwinConfig config, const PlanSetup& setup,
                                                   const nlohmann::json& inputs, const BeforeOutputs& before_outputs) {
  const int batches = static_cast<int>(bcli.batches);
  const auto starts = sim::batch_starts(plan.strokes.size(), batches);
  TwinRun run(cli, "paint", std::move(config), static_cast<long>(plan.strokes.size()));
  // The first batch's routine stands for the motion in the fingerprint.
  const sim::TwinTrajectory first_batch = routine_trajectory(
      cli, RunPainter::batch_plan(plan, std::span<const planner::Stroke>(plan.strokes).subspan(0, starts[1])),
      run.twin().config());
  run.set_fingerprint(run_fingerprint(plan, cli, run.twin(), first_batch, {bcli.batches, bcli.replan_iterations}));
  RunPainter painter(run, cli, plan);
  std::optional<BatchCheckpoint> resume;
  if (!cli.resume.empty()) {
    const nlohmann::json where = run.resume(cli.resume);
    const std::string file = (fs::path(cli.resume) / "checkpoint" / "state.bin").string();
    resume = batch_resume_point(where, plan, batches, file);
    painter.resume_at(*resume, where.at("next_segment").get<std::size_t>());
  }
  before_outputs();
  run.open_outputs(true);
  sim::BatchPaintingOptions options;
  options.batches = batches;
  options.replan_iterations = static_cast<int>(bcli.replan_iterations);
  sim::BatchPaintingHooks hooks;
  hooks.batch_starting = [&](const sim::BatchPaintingState& state) {
    painter.batch_starting(state);
    const bool resumed_here = resume && state.batch == resume->state.batch;
    if (state.batch > 0 && cli.checkpoint_every > 0 && !resumed_here) {
      run.save_checkpoint(0);
      run.note("checkpoint at the start of batch " + std::to_string(state.batch + 1));
    }
  };
  hooks.registered = [&](int batch, const Image& registered) {
    write_png(fs::path(cli.out) / ("batch" + std::to_string(batch) + "_registered.png"), registered);
  };
  hooks.batch_done = [&](int done, int total) {
    run.note("batch " + std::to_string(done) + " of " + std::to_string(total) + " painted");
  };
  // docs/reliability.md#signals: a stop during a re-plan checkpoints the
  // batch just painted (its last segment done); the resume photographs and re-plans again.
  hooks.replan_progress = [&](int, int, double) {
    const int signal = stop_signal();
    if (signal == 0) return;
    std::string where = "during the re-plan after " + std::to_string(painter.last_segments()) + " segments of the batch";
    if (cli.checkpoint_every > 0) {
      run.save_checkpoint(painter.last_segments());
      where += "; checkpoint written, resume with --resume " + cli.out;
    }
    run.note("stopped by " + signal_name(signal) + " " + where);
    run.abandon_video();
    throw Interrupted(signal, "stopped by " + signal_name(signal) + " " + where);
  };
  const sim::BatchPaintingResult res = sim::paint_in_batches(painter, plan, setup.objective, setup.model, setup.options,
                                                             options, hooks, resume ? &resume->state : nullptr);
  nlohmann::json report = run.finish(inputs);
  auto list = nlohmann::json::array();
  for (std::size_t k = 0; k + 1 < res.batch_starts.size(); ++k) {
    nlohmann::json b = {{"first_stroke", res.batch_starts[k]}, {"end_stroke", res.batch_starts[k + 1]}};
    if (k < res.markers_found.size()) {
      b["registered_photo"] = "batch" + std::to_string(k + 1) + "_registered.png";
      b["markers_found"] = res.markers_found[k];
    }
    list.push_back(b);
  }
  report["batches"] = {{"count", list.size()}, {"replan_iterations", bcli.replan_iterations}, {"list", list}};
  return {Executed{std::move(report), run.timings()}, res.executed};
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

void run_paint(const PlanCli& pcli, const ExecuteCli& cli, const BatchCli& given, const ManualCli& mcli,
               const CLI::App& cmd) {
  install_stop_handlers();
  BatchCli bcli = given;
  if (bcli.replan_iterations == kReplanAsPlanned) bcli.replan_iterations = pcli.iterations;
  // 1. Every option and input, before any output.
  check_execute_options(cli, "paint");
  check_manual_options(mcli, bcli.batches);
  const bool manual = mcli.painter == "manual";
  if (manual && (!cli.resume.empty() || cli.stop_after > 0))
    throw InputError("sfrida paint", cli.resume.empty() ? "--stop-after" : "--resume",
                     "does not go with --painter manual (rerun the same command instead: it re-makes the batches "
                     "from the photos already taken)");
  require_integer_in_range(bcli.batches, sim::BatchPaintingLimits::batches, "sfrida paint", "--batches");
  require_integer_in_range(bcli.replan_iterations, sim::BatchPaintingLimits::replan_iterations, "sfrida paint",
                           "--replan-iters",
                           " (or -1: as many as --iters)");
  const PlanSetup setup = prepare_plan(pcli, "paint");
  // The robot, brush and scene files are read now, not after planning; only
  // the wells wait for the planned palette.
  planner::Plan unplanned;
  unplanned.canvas = setup.options.canvas;
  unplanned.brush = setup.options.brush;
  sim::TwinConfig config = twin_config_for(cli, unplanned, "sfrida paint");
  const nlohmann::json stroke_model = stroke_model_record(setup.model, config.brush.name, pcli.brush_model_file);
  const nlohmann::json provenance = run_provenance(cmd, model_files_read(cli, unplanned.brush));
  if (!cli.quiet && !stroke_model["calibrated_for_brush"].get<bool>())
    std::fprintf(stderr, "paint: %s\n", stroke_model["note"].get<std::string>().c_str());
  // 2. The plan.
  const fs::path out = cli.out;
  if (!cli.resume.empty() && !fs::exists(fs::path(cli.resume) / "checkpoint" / "state.bin"))
    throw InputError((fs::path(cli.resume) / "checkpoint" / "state.bin").string(), "", "no checkpoint to resume from");
  ensure_output_dir(out);
  const auto planning_start = std::chrono::steady_clock::now();
  const planner::PlanResult planned = run_planner(setup, cli.quiet);
  const double planning_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - planning_start).count();
  // Written once a --resume checkpoint is accepted: a refused one leaves the folder as it was.
  const BeforeOutputs write_plan = [&] { write_plan_files(out, planned); };
  const nlohmann::json inputs = {{"plan", "plan.json"}};
  config.well_colors = sim::plan_well_colors(planned.plan, config.layout.palette.wells.size());
  // 3. The execution.
  Executed run;
  planner::Plan executed = planned.plan;
  const auto started = std::chrono::steady_clock::now();
  if (manual) {
    write_plan();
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
    run = execute_plan(cli, "paint", planned.plan, std::move(config), inputs, write_plan);
  } else {
    std::tie(run, executed) =
        execute_in_batches(cli, bcli, planned.plan, std::move(config), setup, inputs, write_plan);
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
  report["outputs"]["config"] = "config.toml";
  report["provenance"] = provenance;
  write_json_atomic(out / "timings.json", run.timings);
  write_json_atomic(out / "report.json", report);
  write_run_config(out, cmd);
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
  cmd->add_option("--out", cli->out, "output folder (created; with --resume DIR and no --out: DIR)");
  add_execute_options(cmd, *cli);
  cmd->callback([cli, plan_file, cmd] {
    default_out_to_resume(*cli);
    run_execute(*cli, *plan_file, *cmd);
  });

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
  paint->add_option("--out", ecli->out, "output folder (created; with --resume DIR and no --out: DIR)");
  auto pcli = add_plan_options(paint);
  add_execute_options(paint, *ecli);
  paint->add_option("--batches", bcli->batches,
                    "execute in B batches, re-planning the rest after each, " + sim::BatchPaintingLimits::batches.help())
      ->capture_default_str();
  paint->add_option("--replan-iters", bcli->replan_iterations,
                    "optimization iterations of each re-plan, " + sim::BatchPaintingLimits::replan_iterations.help() +
                        " (default -1: as many as --iters)")
      ->capture_default_str();
  auto mcli = std::make_shared<ManualCli>();
  add_manual_options(paint, *mcli);
  paint->callback([pcli, ecli, bcli, mcli, paint] {
    default_out_to_resume(*ecli);
    run_paint(*pcli, *ecli, *bcli, *mcli, *paint);
  });
}

}  // namespace sfrida::app
