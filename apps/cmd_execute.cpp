// `sfrida execute`: runs a plan on the MuJoCo twin and leaves a run folder
// (painted.png, canvas.png, video.mp4, scene.xml, report.json, log.txt,
// checkpoint/). `sfrida paint`: `sfrida plan` (the same program, same
// options) followed by execute and a comparison of planned.png with the canvas.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "sfrida/planner/atomic_file.hpp"
#include "sfrida/planner/color.hpp"
#include "sfrida/planner/color_difference.hpp"
#include "sfrida/planner/error.hpp"
#include "sfrida/planner/image_losses.hpp"
#include "sfrida/planner/json_io.hpp"
#include "sfrida/planner/plan.hpp"
#include "sfrida/sim/painting_routine.hpp"
#include "sfrida/sim/robot_model.hpp"
#include "sfrida/sim/twin.hpp"
#include "sfrida/sim/twin_routine.hpp"
#include "sfrida/sim/video_writer.hpp"

extern char** environ;

namespace sfrida::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct ExecuteCli {
  std::string plan, out, robot{"xarm7"}, brush, resume, routine{"trajectory"};
  double video_fps{30.0}, video_speed{4.0};
  bool no_video{false}, quiet{false};
  long long checkpoint_every{10}, stop_after{0};
};

void require(bool ok, const std::string& cmd, const std::string& option, const std::string& reason) {
  if (!ok) throw InputError("sfrida " + cmd, option, reason);
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void write_frame_png(const fs::path& path, const sim::RgbFrame& f) {
  Image img(f.width, f.height);
  for (std::size_t i = 0; i < f.rgb.size(); ++i) img.rgb[i] = f.rgb[i] / 255.0;
  write_png(path, img);
}

nlohmann::json strokes_json(const sim::TwinStats& s) {
  auto a = nlohmann::json::array();
  for (const auto& r : s.strokes)
    a.push_back({{"stroke", r.stroke},
                 {"t_start_s", r.t_start},
                 {"t_end_s", r.t_end},
                 {"contact_steps", r.contact_steps},
                 {"max_force_n", r.max_force},
                 {"deposited_coat_m2", r.deposited},
                 {"load_before_coat_m2", r.load_before},
                 {"load_after_coat_m2", r.load_after}});
  return a;
}

// Executes `plan_path` into `out`; returns the report (already written).
nlohmann::json run_execute(const ExecuteCli& cli, const std::string& command) {
  const auto t_start = Clock::now();
  // 1. Options and every input, before any output.
  require(!cli.out.empty(), command, "--out", "must name an output folder");
  require(cli.routine == "trajectory" || cli.routine == "twin", command, "--routine = " + cli.routine,
          "must be trajectory or twin");
  require(cli.robot == "xarm7" || cli.robot == "xarm6", command, "--robot = " + cli.robot, "must be xarm7 or xarm6");
  require(std::isfinite(cli.video_fps) && cli.video_fps > 0 && cli.video_fps <= 240, command,
          "--video-fps = " + format_number(cli.video_fps), "must be in (0, 240]");
  require(std::isfinite(cli.video_speed) && cli.video_speed > 0 && cli.video_speed <= 1000, command,
          "--video-speed = " + format_number(cli.video_speed), "must be in (0, 1000]");
  require(cli.checkpoint_every >= 0 && cli.checkpoint_every <= 100000, command,
          "--checkpoint-every = " + std::to_string(cli.checkpoint_every), "must be in [0, 100000]");
  const Plan plan = read_plan(cli.plan);
  const fs::path models = sim::find_models_dir();
  sim::TwinConfig config = sim::make_twin_config(models, cli.robot, cli.brush, plan.brush,
                                                 sim::plan_well_colors(plan, 12));
  if (!(plan.canvas == config.layout.canvas.size))
    throw InputError(cli.plan, "canvas", "the plan's canvas size differs from the scene's (" +
                                             format_number(config.layout.canvas.size.width) + " x " +
                                             format_number(config.layout.canvas.size.height) + " m)");
  // The painting routine (dip, stroke, clean) as a joint trajectory: the
  // trajectory part's by default, the twin's own Cartesian routine on request.
  sim::TwinTrajectory traj;
  if (cli.routine == "twin") {
    traj = sim::build_routine(plan, config.robot, config.brush, config.layout, config.home);
  } else {
    sim::JointVector home(config.robot.dof());
    for (int j = 0; j < config.robot.dof(); ++j) home[j] = config.home[static_cast<std::size_t>(j)];
    const sim::PaintingRoutine routine = sim::build_painting_routine(plan, config.robot, config.layout, config.brush, home);
    traj = sim::sample_for_twin(routine.trajectory, 0.004);
  }
  sim::Twin twin(std::move(config));
  std::size_t first_segment = 0;
  std::string resumed_from;
  if (!cli.resume.empty()) {
    const fs::path cp = fs::path(cli.resume) / "checkpoint" / "state.bin";
    if (!fs::exists(cp)) throw InputError(cp.string(), "", "no checkpoint to resume from");
    const std::string extra = twin.load_checkpoint(cp);
    const auto j = nlohmann::json::parse(extra, nullptr, false);
    if (!j.is_object() || !j.contains("next_segment") || !j["next_segment"].is_number_unsigned())
      throw InputError(cp.string(), "next_segment", "missing in the checkpoint");
    first_segment = j["next_segment"].get<std::size_t>();
    if (first_segment > traj.segments.size()) throw InputError(cp.string(), "next_segment", "beyond the plan");
    resumed_from = cli.resume;
  }

  // 2. Outputs.
  const fs::path out = cli.out;
  ensure_output_dir(out);
  if (cli.checkpoint_every > 0) fs::create_directories(out / "checkpoint");
  const double period = cli.video_speed / cli.video_fps;
  std::unique_ptr<sim::VideoWriter> video;
  if (!cli.no_video)
    video = std::make_unique<sim::VideoWriter>(out / "video.mp4", twin.config().video_width,
                                               twin.config().video_height, cli.video_fps);
  std::vector<std::string> log;
  auto note = [&](const std::string& line) {
    std::ostringstream s;
    s << "t=" << format_number(std::round(twin.stats().sim_time * 1000.0) / 1000.0) << "s " << line;
    log.push_back(s.str());
  };
  note("execute " + cli.plan + ": " + std::to_string(plan.strokes.size()) + " strokes, " +
       std::to_string(traj.segments.size()) + " segments, robot " + cli.robot + ", brush " +
       twin.config().brush.name + " (simulated as " + std::to_string(twin.simulated_brush().bristle_count) + " x " +
       std::to_string(twin.simulated_brush().segments_per_bristle) + ")");
  if (!resumed_from.empty()) note("resumed from " + resumed_from + " at segment " + std::to_string(first_segment));

  const long n_strokes = static_cast<long>(plan.strokes.size());
  ProgressBar bar(command == "paint" ? "paint" : "execute", n_strokes, progress_wanted(cli.quiet));
  long strokes_done = 0;
  bool stopped = false;
  sim::TwinCallbacks cb;
  cb.video_period = video ? period : 0.0;
  cb.video_frame = [&](const sim::RgbFrame& f) { video->write(f); };
  std::size_t stop_at = traj.segments.size();
  cb.segment_done = [&](std::size_t si) {
    const sim::TwinSegment& seg = traj.segments[si];
    note(std::string(sim::to_word(seg.kind)) + (seg.stroke >= 0 ? " stroke " + std::to_string(seg.stroke) : "") +
         (seg.well >= 0 ? " well " + std::to_string(seg.well) : "") + " done");
    const bool stroke_end = seg.kind == sim::SegmentKind::stroke;
    if (!stroke_end) return;
    strokes_done = seg.stroke + 1;
    bar.update(strokes_done, "stroke " + std::to_string(strokes_done) + " of " + std::to_string(n_strokes));
    const bool checkpoint = cli.checkpoint_every > 0 && strokes_done % cli.checkpoint_every == 0;
    if (checkpoint) {
      twin.save_checkpoint(out / "checkpoint" / "state.bin",
                           nlohmann::json{{"next_segment", si + 1}, {"strokes_done", strokes_done}}.dump());
      note("checkpoint after stroke " + std::to_string(seg.stroke));
    }
    if (cli.stop_after > 0 && strokes_done >= cli.stop_after) stop_at = si + 1;
  };
  // Run segment by segment so that --stop-after can cut the run at a stroke.
  std::size_t si = first_segment;
  while (si < traj.segments.size()) {
    const sim::TwinRunResult r = twin.run(traj, si, si + 1, 0.0, cb);
    if (r.status != sim::TwinStatus::ok) {
      note(std::string("FAILED: ") + r.message);
      throw RuntimeFailure(r.message);
    }
    ++si;
    if (si >= stop_at && si < traj.segments.size()) {
      stopped = true;
      break;
    }
  }
  bar.finish();
  if (stopped) {
    if (video) video.reset();  // abandons the partial video
    throw RuntimeFailure("interrupted after stroke " + std::to_string(strokes_done - 1) +
                         " (--stop-after); resume with --resume " + out.string());
  }
  long frames = 0;
  if (video) {
    frames = video->frames();
    video->close();
  }

  // 3. Pictures and report.
  const sim::RgbFrame photo = twin.photograph_top();
  write_frame_png(out / "painted.png", photo);
  const Image canvas = twin.canvas_image();
  write_png(out / "canvas.png", canvas);
  write_file_atomic(out / "scene.xml", twin.scene_xml());
  const sim::TwinStats& st = twin.stats();
  const double wall = seconds_since(t_start);
  nlohmann::json report = nlohmann::json::object();
  report["format"] = "sfrida.report";
  report["version"] = 1;
  report["command"] = command;
  report["sfrida_version"] = SFRIDA_VERSION;
  report["inputs"] = {{"plan", cli.plan}, {"robot", cli.robot}, {"brush", twin.config().brush.name}, {"routine", cli.routine},
                      {"resumed_from", resumed_from}};
  report["twin"] = {{"timestep_s", twin.config().scene.timestep},
                    {"integrator", twin.config().scene.integrator},
                    {"bristles", twin.simulated_brush().bristle_count},
                    {"segments_per_bristle", twin.simulated_brush().segments_per_bristle},
                    {"texel_size_m", twin.config().paint.texel_size},
                    {"canvas_texels", {twin.paint().width(), twin.paint().height()}}};
  report["sim_time_s"] = st.sim_time;
  report["wall_time_s"] = wall;
  report["physics_wall_s"] = st.wall_physics;
  report["real_time_factor"] = wall > 0 ? st.sim_time / wall : 0.0;
  report["physics_real_time_factor"] = st.wall_physics > 0 ? st.sim_time / st.wall_physics : 0.0;
  report["steps"] = st.steps;
  report["tracking_error_rad"] = {{"max", st.max_tracking_error}, {"rms", st.rms_tracking_error()}};
  report["contacts"] = {{"canvas", st.canvas_contacts}, {"wells", st.well_contacts}, {"water", st.water_contacts},
                        {"rag", st.rag_contacts},       {"ferrule_canvas", st.ferrule_contacts},
                        {"max_per_step", st.max_contacts}};
  report["paint_on_canvas_coat_m2"] = twin.paint().total_volume();
  report["strokes"] = strokes_json(st);
  report["video"] = {{"written", video != nullptr}, {"fps", cli.video_fps}, {"speed", cli.video_speed},
                     {"frames", frames}, {"width", twin.config().video_width},
                     {"height", twin.config().video_height}};
  report["outputs"] = {{"painted", "painted.png"}, {"canvas", "canvas.png"}, {"scene", "scene.xml"},
                       {"video", video ? "video.mp4" : ""}, {"log", "log.txt"}, {"report", "report.json"}};
  note("done: sim " + format_number(std::round(st.sim_time * 100) / 100) + " s, wall " +
       format_number(std::round(wall * 100) / 100) + " s");
  std::string text;
  for (const auto& l : log) text += l + "\n";
  write_file_atomic(out / "log.txt", text);
  write_json_atomic(out / "report.json", report);
  if (!cli.quiet)
    std::cout << command << ": " << plan.strokes.size() << " strokes in " << format_number(std::round(st.sim_time * 10) / 10)
              << " s of sim time (" << format_number(std::round(wall * 10) / 10) << " s wall); wrote " << out.string()
              << "\n";
  return report;
}

void add_execute_options(CLI::App* cmd, ExecuteCli& cli) {
  cmd->add_option("--robot", cli.robot, "xarm7 or xarm6")->capture_default_str();
  cmd->add_option("--brush", cli.brush, "brush spec file (sfrida.brush v1); default models/brushes/<plan brush>.json");
  cmd->add_option("--video-fps", cli.video_fps, "video frame rate")->capture_default_str();
  cmd->add_option("--video-speed", cli.video_speed, "time-lapse factor: sim seconds per video second")
      ->capture_default_str();
  cmd->add_flag("--no-video", cli.no_video, "do not write video.mp4");
  cmd->add_option("--routine", cli.routine,
                  "joint trajectory: trajectory (the painting routine of sfrida trajectory) or twin (the twin's own)")
      ->capture_default_str();
  cmd->add_option("--resume", cli.resume, "continue the interrupted run whose folder is DIR (its checkpoint/)");
  cmd->add_option("--checkpoint-every", cli.checkpoint_every, "write checkpoint/ every N strokes (0: never)")
      ->capture_default_str();
  cmd->add_option("--stop-after", cli.stop_after, "stop after N strokes, as if interrupted (for tests)");
  cmd->add_flag("--quiet", cli.quiet, "no progress bar and no summary line");
}

// Runs this program's `plan` subcommand (same options, same code) and
// returns its exit status.
int run_plan_subcommand(const std::vector<std::string>& args) {
  std::vector<std::string> argv_s{"/proc/self/exe", "plan"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid{};
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
    throw RuntimeFailure("cannot start the planner");
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

}  // namespace

void add_execute_command(CLI::App& app) {
  auto cli = std::make_shared<ExecuteCli>();
  auto* cmd = app.add_subcommand(
      "execute",
      "Execute a plan on the MuJoCo twin (xArm + compliant brush, contact-driven paint, OSMesa\n"
      "rendering). Writes DIR/painted.png (top-camera photo), canvas.png (the paint buffer),\n"
      "video.mp4, scene.xml, report.json, log.txt and checkpoint/.");
  cmd->add_option("--plan", cli->plan, "plan file (sfrida.plan v1)")->required();
  cmd->add_option("--out", cli->out, "output folder (created)")->required();
  add_execute_options(cmd, *cli);
  cmd->callback([cli] { run_execute(*cli, "execute"); });

  auto pcli = std::make_shared<ExecuteCli>();
  auto* paint = app.add_subcommand(
      "paint",
      "Plan and execute: `sfrida plan` with the plan options (--target, --strokes, --iters,\n"
      "--seed, the guidance options such as --audio ...; see `sfrida plan --help`), then\n"
      "execute on the twin, then compare planned.png with the canvas (SSIM, L1, mean CIEDE2000).");
  paint->add_option("--out", pcli->out, "output folder (created)")->required();
  add_execute_options(paint, *pcli);
  paint->allow_extras();
  paint->callback([pcli, paint] {
    std::vector<std::string> plan_args = paint->remaining();
    require(!pcli->out.empty(), "paint", "--out", "must name an output folder");
    plan_args.push_back("--out");
    plan_args.push_back(pcli->out);
    if (pcli->quiet) plan_args.push_back("--quiet");
    const int status = run_plan_subcommand(plan_args);
    if (status == 2) throw InputError("sfrida paint", "plan options", "the planner rejected its input (see above)");
    if (status != 0) throw RuntimeFailure("the planner failed (status " + std::to_string(status) + ")");
    ExecuteCli ecli = *pcli;
    ecli.plan = (fs::path(pcli->out) / "plan.json").string();
    const nlohmann::json plan_report = parse_json_file(fs::path(pcli->out) / "report.json");
    nlohmann::json report = run_execute(ecli, "paint");
    report["plan_report"] = plan_report;
    // Compare what was planned with what was painted, at the planned raster.
    const Image planned = read_image(fs::path(pcli->out) / "planned.png");
    const Image canvas = resize_area(read_image(fs::path(pcli->out) / "canvas.png"), planned.width, planned.height);
    double de = 0.0;
    for (int v = 0; v < planned.height; ++v)
      for (int u = 0; u < planned.width; ++u) de += ciede2000(planned.pixel(u, v), canvas.pixel(u, v));
    de /= static_cast<double>(planned.width) * planned.height;
    report["metrics"] = {{"planned_vs_canvas",
                          {{"ssim", ssim(planned, canvas)}, {"l1", mean_l1(planned, canvas)}, {"mean_delta_e2000", de}}}};
    report["outputs"]["plan"] = "plan.json";
    report["outputs"]["planned"] = "planned.png";
    report["inputs"]["plan_options"] = paint->remaining();
    write_json_atomic(fs::path(pcli->out) / "report.json", report);
    if (!pcli->quiet)
      std::cout << "paint: planned vs painted: SSIM " << format_number(std::round(ssim(planned, canvas) * 1000) / 1000)
                << ", mean dE2000 " << format_number(std::round(de * 100) / 100) << "\n";
  });
}

}  // namespace sfrida::app
