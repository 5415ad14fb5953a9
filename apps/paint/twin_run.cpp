// The execution shared by `sfrida execute` and `sfrida paint`.
#include "paint/twin_run.hpp"

#include "common/stop_signal.hpp"
#include "paint/run_fingerprint.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/stopwatch.hpp"
#include "sfrida/core/json_io.hpp"
#include "sfrida/core/range.hpp"
#include "sfrida/core/report.hpp"
#include "sfrida/calibration/calibrate_twin.hpp"
#include "sfrida/motion/painting_routine.hpp"
#include "sfrida/render/video_overlay.hpp"
#include "sfrida/robot/robot_model.hpp"

namespace sfrida::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Paint wells of the scene that the plan's palette fills.
constexpr std::size_t kPaintWells = 12;
// joints.csv: the arm's joint positions every 20 ms of sim time, enough to
// replay the motion (docs/twin.md#video).
constexpr double kJointSamplePeriod = 0.02;  // [s]

std::string joints_header(const sim::RobotModel& robot) {
  std::string h = "time_s";
  for (const auto& j : robot.joints) h += "," + j.name + "_rad";
  return h + "\n";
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

// The paint thread pays where the second core has room beside the video's
// drawing: without a video, or with frames at least this far apart in sim
// time. Measured on a 100-stroke execute (docs/performance.md#the-painting-run):
// frames every 0.64 s (--video-fps 25 --video-speed 16), 0.89-0.985x the wall
// time in line over five pairs; every 0.32 s (the demo's 25 and 8), 1.03-1.04x:
// the video's thread then fills that core, and a third busy thread slows both.
constexpr double kPaintThreadMinFramePeriod = 0.5;  // [s]

sim::TwinConfig with_paint_thread_choice(sim::TwinConfig config, const ExecuteCli& cli) {
  config.paint_thread = cli.no_video || cli.video_speed / cli.video_fps >= kPaintThreadMinFramePeriod;
  return config;
}

}  // namespace

void add_execute_options(CLI::App* cmd, ExecuteCli& cli) {
  add_robot_option(cmd, cli.robot);
  add_models_option(cmd, cli.models);
  add_scene_option(cmd, cli.scene);
  cmd->add_option("--brush", cli.brush, "brush spec file (sfrida.brush v1); default MODELS/brushes/<plan brush>.json");
  cmd->add_option("--video-fps", cli.video_fps, "video frame rate, " + ExecuteLimits::video_fps.help())
      ->capture_default_str();
  cmd->add_option("--video-speed", cli.video_speed,
                  "time-lapse factor: sim seconds per video second, " + ExecuteLimits::video_speed.help())
      ->capture_default_str();
  cmd->add_flag("--no-video", cli.no_video, "do not write video.mp4");
  cmd->add_option("--resume", cli.resume,
                  "continue the interrupted run whose folder is DIR (its checkpoint/), into DIR unless --out is given");
  cmd->add_option("--checkpoint-every", cli.checkpoint_every,
                  "write checkpoint/ every N strokes (0: never), " + ExecuteLimits::checkpoint_every.help())
      ->capture_default_str();
  add_quiet_flag(cmd, cli.quiet);
  // For tests, hidden from --help (docs/cli.md#hidden-options): the twin's own
  // Cartesian routine instead of the trajectory's, and a simulated interruption.
  cmd->add_option("--routine", cli.routine,
                  "joint trajectory: trajectory (the painting routine of sfrida trajectory) or twin (the twin's own)")
      ->capture_default_str()->group("");
  cmd->add_option("--stop-after", cli.stop_after, "stop after N strokes, as if interrupted (for tests)")->group("");
}

void default_out_to_resume(ExecuteCli& cli) {
  if (cli.out.empty()) cli.out = cli.resume;
}

std::filesystem::path models_dir_of(const ExecuteCli& cli) {
  return cli.models.empty() ? sim::find_models_dir() : fs::path(cli.models);
}

std::filesystem::path scene_file_of(const ExecuteCli& cli) {
  return cli.scene.empty() ? models_dir_of(cli) / "scene.json" : fs::path(cli.scene);
}

void check_execute_options(const ExecuteCli& cli, const std::string& command) {
  const std::string who = "sfrida " + command;
  if (cli.out.empty()) throw InputError(who, "--out", "must name an output folder (or --resume DIR: the run continues into DIR)");
  if (cli.routine != "trajectory" && cli.routine != "twin")
    throw InputError(who, "--routine = " + cli.routine, "must be trajectory or twin");
  require_in_range(cli.video_fps, ExecuteLimits::video_fps, who, "--video-fps");
  require_in_range(cli.video_speed, ExecuteLimits::video_speed, who, "--video-speed");
  require_integer_in_range(cli.checkpoint_every, ExecuteLimits::checkpoint_every, who, "--checkpoint-every");
  if (cli.stop_after < 0) throw InputError(who, "--stop-after = " + std::to_string(cli.stop_after), "must be >= 0");
}

sim::TwinConfig twin_config_for(const ExecuteCli& cli, const planner::Plan& plan, const std::string& plan_file) {
  sim::TwinConfig config =
      sim::make_twin_config(models_dir_of(cli), cli.robot, cli.brush, plan.brush, sim::plan_well_colors(plan, kPaintWells),
                            cli.scene);
  if (!(plan.canvas == config.layout.canvas.size))
    throw InputError(plan_file, "canvas", "the plan's canvas size differs from the scene's (" +
                                              format_number(config.layout.canvas.size.width) + " x " +
                                              format_number(config.layout.canvas.size.height) + " m)");
  return config;
}

sim::TwinTrajectory routine_trajectory(const ExecuteCli& cli, const planner::Plan& plan, const sim::TwinConfig& config,
                                       int first_stroke) {
  sim::JointVector home(config.robot.dof());
  for (int j = 0; j < config.robot.dof(); ++j) home[j] = config.home[static_cast<std::size_t>(j)];
  sim::PaintingRoutineOptions options;
  if (cli.routine == "twin") options.motion = sim::Motion::cartesian_min_jerk;
  const sim::PaintingRoutine routine =
      sim::build_painting_routine(plan, config.robot, config.layout, config.brush, home, options);
  sim::TwinTrajectory traj = sim::sample_for_twin(routine.trajectory, sim::kTwinSamplePeriod);
  for (auto& seg : traj.segments)
    if (seg.stroke >= 0) seg.stroke += first_stroke;
  return traj;
}

TwinRun::TwinRun(const ExecuteCli& cli, std::string command, sim::TwinConfig config, long total_strokes)
    : cli_(cli),
      command_(std::move(command)),
      out_(cli.out),
      twin_(with_paint_thread_choice(std::move(config), cli)),
      progress_(command_, total_strokes, progress_wanted(cli.quiet)),
      total_strokes_(total_strokes),
      start_(Clock::now()) {}

void TwinRun::open_outputs(bool checkpoints) {
  ensure_output_dir(out_);  // also removes the temporaries a killed run left
  if (checkpoints && cli_.checkpoint_every > 0) fs::create_directories(out_ / "checkpoint");
  remove_stale_temporaries(out_ / "checkpoint");
  // A resumed run continues the log; a new run starts it afresh.
  log_file_ = std::fopen((out_ / "log.txt").c_str(), cli_.resume.empty() ? "w" : "a");
  if (log_file_ == nullptr) throw InputError((out_ / "log.txt").string(), "", "cannot write the log");
  for (const auto& text : pending_log_) std::fputs((text + "\n").c_str(), log_file_);
  pending_log_.clear();
  std::fflush(log_file_);
  if (cli_.no_video) return;
  video_ = std::make_unique<sim::VideoWriter>(out_ / "video.mp4", twin_.config().video_width,
                                              twin_.config().video_height, cli_.video_fps);
  // Frames come from the twin's video thread: only that thread writes here.
  twin_.start_video([this](const sim::RgbFrame& frame) {
    const auto t = Clock::now();
    video_->write(frame);
    encode_seconds_ += seconds_since(t);
  });
}

TwinRun::~TwinRun() {
  twin_.stop_video();  // its thread writes into video_, which goes first
  if (log_file_ != nullptr) std::fclose(log_file_);
}

void TwinRun::note(const std::string& line) {
  const std::string text = "t=" + format_fixed(twin_.stats().sim_time, 3) + "s " + line;
  if (log_file_ == nullptr) {
    pending_log_.push_back(text);
    return;
  }
  // Flushed line by line: a run that fails or is killed leaves its log up to there.
  std::fputs((text + "\n").c_str(), log_file_);
  std::fflush(log_file_);
}

void TwinRun::save_checkpoint(std::size_t next_segment) {
  queue_checkpoint(next_segment);
  checkpoint_writer_.wait();  // on disk when this returns
}

void TwinRun::queue_checkpoint(std::size_t next_segment) {
  const auto t = Clock::now();
  nlohmann::json extra = checkpoint_extra_;
  extra["fingerprint"] = fingerprint_;
  extra["next_segment"] = next_segment;
  extra["strokes_done"] = twin_.stats().strokes.size();
  extra["joint_rows"] = joint_rows_;
  extra["joints_bytes"] = joints_csv_.size();
  // joints.csv so far beside the state: only ever appended to, so a copy
  // newer than state.bin (a kill between the two writes) still holds the
  // rows state.bin counts as its first joints_bytes. Written whole at a
  // run's first checkpoint, then only the rows since (it grows to 8 MB at
  // 400 strokes; docs/reliability.md#atomic-writes). Both writes, and the
  // compression of the state, run on the writer's thread, in this order.
  const bool whole = checkpoint_joints_bytes_ == 0 || checkpoint_joints_bytes_ > joints_csv_.size();
  std::string rows = whole ? joints_csv_ : joints_csv_.substr(checkpoint_joints_bytes_);
  checkpoint_joints_bytes_ = joints_csv_.size();
  sim::CheckpointFile state = twin_.checkpoint(extra.dump());
  const fs::path folder = out_ / "checkpoint";
  checkpoint_writer_.submit([folder, whole, rows = std::move(rows), state = std::move(state)] {
    if (whole)
      write_file_atomic(folder / "joints.csv", rows);
    else
      append_file_durably(folder / "joints.csv", rows);
    write_file_atomic(folder / "state.bin", sim::encode_checkpoint(state));
  });
  checkpoint_seconds_ += seconds_since(t);
}

nlohmann::json TwinRun::resume(const std::string& dir) {
  const fs::path cp = fs::path(dir) / "checkpoint" / "state.bin";
  if (!fs::exists(cp)) throw InputError(cp.string(), "", "no checkpoint to resume from");
  const std::string extra = twin_.load_checkpoint(cp, [&](const std::string& text) {
    const auto saved = nlohmann::json::parse(text, nullptr, false);
    const auto differ = fingerprint_differences(saved.is_object() ? saved.value("fingerprint", nlohmann::json()) : saved,
                                                fingerprint_);
    if (differ.empty()) return;
    std::string list;
    for (const auto& d : differ) list += (list.empty() ? "" : "; ") + d;
    throw InputError(cp.string(), "", "written for a different run, not resumed: " + list +
                                          ". Rerun without --resume, or resume with the inputs of the checkpoint");
  });
  auto j = nlohmann::json::parse(extra, nullptr, false);
  if (!j.is_object() || !j.contains("next_segment") || !j["next_segment"].is_number_unsigned())
    throw InputError(cp.string(), "next_segment", "missing in the checkpoint");
  resumed_file_ = cp.string();
  restore_joints(fs::path(dir) / "checkpoint" / "joints.csv", j);
  const bool batched = j.contains("batch") && j["batch"].contains("batch") && j["batch"]["batch"].is_number_integer();
  note("resumed from " + dir + " at segment " + std::to_string(j["next_segment"].get<std::size_t>()) +
       (batched ? " of batch " + std::to_string(j["batch"]["batch"].get<long long>() + 1) : ""));
  return j;
}

void TwinRun::restore_joints(const fs::path& file, const nlohmann::json& where) {
  if (!where.contains("joints_bytes") || !where["joints_bytes"].is_number_unsigned() || !where.contains("joint_rows") ||
      !where["joint_rows"].is_number_integer())
    throw InputError(resumed_file_, "joints_bytes", "missing in the checkpoint");
  const auto bytes = where["joints_bytes"].get<std::size_t>();
  std::ifstream in(file, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw InputError(file.string(), "", "cannot be read");
  if (text.size() < bytes || (bytes > 0 && text[bytes - 1] != '\n'))
    throw InputError(file.string(), "", "holds fewer joint rows than the checkpoint counts: not resumed");
  text.resize(bytes);
  joints_csv_ = std::move(text);
  joint_rows_ = where["joint_rows"].get<long>();
  checkpoint_joints_bytes_ = 0;  // the next checkpoint writes the file whole
}

std::size_t TwinRun::next_segment(const nlohmann::json& where, std::size_t segments) const {
  const auto first = where.at("next_segment").get<std::size_t>();
  if (first > segments) throw InputError(resumed_file_, "next_segment", "beyond the plan");
  return first;
}

std::vector<std::string> TwinRun::caption() const {
  const sim::TwinStats& st = twin_.stats();
  return {"strokes " + std::to_string(st.strokes.size()) + " / " + std::to_string(total_strokes_),
          "sim " + format_fixed(st.sim_time, 1) + " s  (" + format_number(cli_.video_speed) + "x)"};
}

bool TwinRun::run(const sim::TwinTrajectory& traj, std::size_t first, double t0, bool checkpoints) {
  sim::TwinCallbacks cb;
  cb.video_period = video_ ? cli_.video_speed / cli_.video_fps : 0.0;
  cb.video_caption = [this] { return caption(); };
  cb.sample_period = kJointSamplePeriod;
  cb.sample = [&](double t) {
    const auto t_sample = Clock::now();
    char cell[32];
    std::snprintf(cell, sizeof cell, "%.3f", t);
    joints_csv_ += cell;
    for (const double q : twin_.arm_positions()) {
      const double micro = std::round(q * 1e6) / 1e6;  // no "-0.000000"
      std::snprintf(cell, sizeof cell, ",%.6f", micro == 0.0 ? 0.0 : micro);
      joints_csv_ += cell;
    }
    joints_csv_ += "\n";
    ++joint_rows_;
    sample_seconds_ += seconds_since(t_sample);
  };
  bool stop = false;
  cb.segment_done = [&](std::size_t si) {
    const sim::TwinSegment& seg = traj.segments[si];
    note(std::string(sim::to_word(seg.kind)) + (seg.stroke >= 0 ? " stroke " + std::to_string(seg.stroke) : "") +
         (seg.well >= 0 ? " well " + std::to_string(seg.well) : "") + " done");
    if (seg.kind != sim::SegmentKind::stroke) return;
    const long done = seg.stroke + 1;
    progress_.update(done, "stroke " + std::to_string(done) + " of " + std::to_string(total_strokes_));
    if (checkpoints && cli_.checkpoint_every > 0 && done % cli_.checkpoint_every == 0) {
      queue_checkpoint(si + 1);
      note("checkpoint after stroke " + std::to_string(seg.stroke));
    }
    if (cli_.stop_after > 0 && done >= cli_.stop_after) stop = true;
  };
  // Segment by segment, so that --stop-after can cut the run at a stroke.
  for (std::size_t si = first; si < traj.segments.size(); ++si) {
    const sim::TwinRunResult r = twin_.run(traj, si, si + 1, t0, cb);
    if (r.status != sim::TwinStatus::ok) {
      note(std::string("FAILED: ") + r.message);
      throw RuntimeFailure(r.message);
    }
    if (const int signal = stop_signal(); signal != 0) {
      // docs/reliability.md#signals: checkpoint where we are, log it, no temporary left.
      std::string where = "after segment " + std::to_string(si);
      if (checkpoints && cli_.checkpoint_every > 0) {
        save_checkpoint(si + 1);
        where += "; checkpoint written, resume with --resume " + out_.string();
      }
      note("stopped by " + signal_name(signal) + " " + where);
      abandon_video();
      throw Interrupted(signal, "stopped by " + signal_name(signal) + " " + where);
    }
    if (stop && si + 1 < traj.segments.size()) {
      checkpoint_writer_.wait();
      note("stopped after stroke " + std::to_string(cli_.stop_after - 1) + " (--stop-after)");
      abandon_video();  // the partial video
      return false;
    }
  }
  return true;
}

void TwinRun::abandon_video() {
  progress_.finish();
  twin_.stop_video();
  video_.reset();  // stops ffmpeg and removes its temporary video
}

nlohmann::json TwinRun::finish(const nlohmann::json& inputs) {
  checkpoint_writer_.wait();
  progress_.finish();
  long frames = 0;
  if (video_) {
    twin_.finish_video();
    frames = video_->frames();
    video_->close();
  }
  write_png(out_ / "painted.png", sim::to_image(twin_.photograph_top()));
  write_png(out_ / "canvas.png", twin_.canvas_image());
  write_file_atomic(out_ / "scene.xml", twin_.scene_xml());
  write_file_atomic(out_ / "joints.csv", joints_header(twin_.config().robot) + joints_csv_);
  const sim::TwinStats& st = twin_.stats();
  wall_seconds_ = std::chrono::duration<double>(Clock::now() - start_).count();
  const sim::TwinConfig& cfg = twin_.config();
  nlohmann::json report = report_header(command_);
  report["inputs"] = inputs;
  report["inputs"]["robot"] = cli_.robot;
  report["inputs"]["brush"] = cfg.brush.name;
  report["inputs"]["routine"] = cli_.routine;
  report["twin"] = {{"timestep_s", cfg.scene.timestep},
                    {"integrator", cfg.scene.integrator},
                    {"bristles", twin_.simulated_brush().bristle_count},
                    {"segments_per_bristle", twin_.simulated_brush().segments_per_bristle},
                    {"texel_size_m", cfg.paint.texel_size},
                    {"canvas_texels", {twin_.paint().width(), twin_.paint().height()}}};
  report["sim_time_s"] = st.sim_time;
  report["steps"] = st.steps;
  report["tracking_error_rad"] = {{"max", st.max_tracking_error}, {"rms", st.rms_tracking_error()}};
  // docs/twin.md#control: where actuators + feed-forward reached a joint's URDF effort.
  report["torque_limits"] = {
      {"clamped_joint_steps", st.effort_clamped_steps},
      {"first_clamp_at_s", st.first_effort_clamp_time < 0.0 ? nlohmann::json() : nlohmann::json(st.first_effort_clamp_time)},
      {"max_demand_over_effort", st.max_effort_demand}};
  report["contacts"] = {{"canvas", st.canvas_contacts}, {"wells", st.well_contacts}, {"water", st.water_contacts},
                        {"rag", st.rag_contacts},       {"ferrule_canvas", st.ferrule_contacts},
                        {"max_per_step", st.max_contacts}};
  report["paint_on_canvas_coat_m2"] = twin_.paint().total_volume();
  report["max_bristle_bend_rad"] = st.max_bristle_bend;
  report["strokes"] = strokes_json(st);
  report["video"] = {{"written", video_ != nullptr}, {"fps", cli_.video_fps}, {"speed", cli_.video_speed},
                     {"frames", frames}, {"width", cfg.video_width}, {"height", cfg.video_height},
                     {"inset_width", cfg.video_inset_width},
                     // After a resume, the video covers the resumed part; joints.csv the whole run.
                     {"joints", {{"file", "joints.csv"}, {"period_s", kJointSamplePeriod}, {"rows", joint_rows_}}}};
  report["outputs"] = {{"painted", "painted.png"}, {"canvas", "canvas.png"}, {"scene", "scene.xml"},
                       {"joints", "joints.csv"},
                       {"video", video_ ? "video.mp4" : ""}, {"log", "log.txt"}, {"report", "report.json"},
                       {"timings", "timings.json"}};
  note("done: sim " + format_fixed(st.sim_time, 2) + " s");
  return report;
}

nlohmann::json TwinRun::timings() const {
  const sim::TwinStats& st = twin_.stats();
  const double wall = wall_seconds_;
  // Wall times differ run to run: here, not in report.json (docs/reliability.md#determinism).
  return {{"format", "sfrida.timings"},
          {"version", 1},
          {"command", command_},
          {"resumed_from", cli_.resume},
          {"wall_time_s", wall},
          {"physics_wall_s", st.wall_physics},
          {"real_time_factor", wall > 0 ? st.sim_time / wall : 0.0},
          {"physics_real_time_factor", st.wall_physics > 0 ? st.sim_time / st.wall_physics : 0.0},
          {"breakdown_s", breakdown()},
          {"paint_on_its_thread", twin_.config().paint_thread},
          {"physics_solver", solver_counts()}};
}

nlohmann::json TwinRun::solver_counts() const {
  // How hard MuJoCo's Newton solver worked per step (docs/performance.md#the-painting-run).
  const sim::TwinStageTimes t = twin_.stage_times();
  const double steps = static_cast<double>(std::max(t.solver_steps, 1L));
  return {{"steps", t.solver_steps},
          {"iteration_limit", twin_.config().scene.solver_iterations},
          {"mean_iterations", static_cast<double>(t.solver_iterations) / steps},
          {"share_at_limit", static_cast<double>(t.solver_steps_at_limit) / steps}};
}

nlohmann::json TwinRun::breakdown() const {
  // docs/performance.md#the-painting-run: where the wall time went, by stage.
  const sim::TwinStageTimes t = twin_.stage_times();
  const auto renderer = [](const sim::RenderTimes& r) {
    return nlohmann::json{{"upload", r.upload}, {"draw", r.draw}, {"readback", r.readback}};
  };
  nlohmann::json b = {{"physics", t.physics},
                      {"control", t.control},
                      {"contacts", t.contacts},
                      {"paint", t.paint},
                      {"paint_thread", t.paint_thread},
                      {"paint_handoff", t.paint_handoff},
                      {"texture_copy", t.texture_copy},
                      {"video_wait", t.video_wait},
                      {"video_scene", t.video_scene},
                      {"video_render", renderer(t.video)},
                      {"photo_render", renderer(t.photo)},
                      {"encode_write", encode_seconds_},
                      {"joint_samples", sample_seconds_},
                      {"checkpoints", checkpoint_seconds_},
                      {"checkpoint_write", checkpoint_writer_.write_seconds()}};
  // The video thread's stages (video_render, encode_write), the paint
  // thread's (paint_thread) and the checkpoint writer's overlap the
  // simulation's: "other" is what the simulation thread spent elsewhere.
  const double counted = t.physics + t.control + t.contacts + t.paint + t.paint_handoff + t.texture_copy +
                         t.video_wait + t.video_scene + t.photo.upload + t.photo.draw + t.photo.readback +
                         sample_seconds_ + checkpoint_seconds_;
  b["other"] = std::max(0.0, wall_seconds_ - counted);
  return b;
}

}  // namespace sfrida::app
