#pragma once
/// One execution on the MuJoCo twin into a run folder, as `sfrida execute`
/// and `sfrida paint` share it: the execute options, the twin built for a
/// plan, trajectories run segment by segment with the overview video, the
/// log (streamed: each line is on disk when the next segment starts), the
/// progress bar, checkpoints and a clean stop on SIGINT/SIGTERM, then
/// painted.png, canvas.png, scene.xml, joints.csv (the arm's joint positions
/// for a replay), the execution part of report.json and timings.json
/// (docs/reliability.md, docs/twin.md#video).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/cli_common.hpp"
#include "paint/checkpoint_writer.hpp"
#include "sfrida/core/range.hpp"
#include "sfrida/stroke/plan.hpp"
#include "sfrida/twin/twin.hpp"
#include "sfrida/render/video_writer.hpp"

namespace sfrida::app {

/// The ranges of the execution options (checked by check_execute_options,
/// shown in --help).
struct ExecuteLimits {
  static constexpr Range video_fps{0.0, 240.0, true};
  static constexpr Range video_speed{0.0, 1000.0, true};
  static constexpr Range checkpoint_every{0, 100000};
};

/// Option values of the execution (shared by execute and paint).
struct ExecuteCli {
  std::string out, robot{"xarm7"}, models, scene, brush, resume, routine{"trajectory"};
  double video_fps{30.0}, video_speed{4.0};
  bool no_video{false}, quiet{false};
  long long checkpoint_every{10}, stop_after{0};
};

/// Adds the execute options (all but --plan and --out) to `cmd`.
void add_execute_options(CLI::App* cmd, ExecuteCli& cli);

/// --resume DIR without --out: the run continues into DIR.
void default_out_to_resume(ExecuteCli& cli);

/// --models DIR, or the models folder found from the program.
std::filesystem::path models_dir_of(const ExecuteCli& cli);
/// --scene, or models/scene.json.
std::filesystem::path scene_file_of(const ExecuteCli& cli);

/// Checks the option values (InputError naming the option).
void check_execute_options(const ExecuteCli& cli, const std::string& command);

/// The twin for `plan`: robot, brush spec (--brush or the plan's brush), scene
/// and the plan's palette in the wells. Throws InputError for a bad file or a
/// plan whose canvas is not the scene's (`plan_file` names the plan).
sim::TwinConfig twin_config_for(const ExecuteCli& cli, const planner::Plan& plan, const std::string& plan_file);

/// The painting routine (dip, stroke, clean) for every stroke of `plan`, as a
/// joint trajectory: the trajectory part's (--routine trajectory, default) or
/// the twin's own Cartesian one. Stroke indices are numbered from `first_stroke`.
sim::TwinTrajectory routine_trajectory(const ExecuteCli& cli, const planner::Plan& plan, const sim::TwinConfig& config,
                                       int first_stroke = 0);

class TwinRun {
 public:
  /// Builds the twin (writes nothing yet). `total_strokes` sizes the progress bar.
  TwinRun(const ExecuteCli& cli, std::string command, sim::TwinConfig config, long total_strokes);
  ~TwinRun();
  /// Creates the run folder (and checkpoint/ when `checkpoints`), removes
  /// the temporaries a killed run left there, opens log.txt (appending when
  /// resuming) and starts the video: call it once every input has been read
  /// and checked.
  void open_outputs(bool checkpoints);

  sim::Twin& twin() { return twin_; }
  /// What the run's continuation depends on (run_fingerprint); checkpoints
  /// carry it and resume() compares it.
  void set_fingerprint(nlohmann::json fingerprint) { fingerprint_ = std::move(fingerprint); }
  /// Adds a line to log.txt, stamped with the sim time, and flushes it
  /// (held until open_outputs()).
  void note(const std::string& line);
  /// Restores --resume DIR's checkpoint; returns where the run goes on: the
  /// checkpoint's text (next_segment, and what set_checkpoint_extra added).
  /// Throws InputError naming the checkpoint when it is missing, corrupt or
  /// was written for a different run (naming what differs).
  nlohmann::json resume(const std::string& dir);
  /// The segment a resumed run goes on from (of resume()'s answer); throws
  /// InputError when it is beyond the `segments` of the trajectory it resumes.
  std::size_t next_segment(const nlohmann::json& where, std::size_t segments) const;
  /// Entries added to every checkpoint from now on (a batched run: where its loop stands).
  void set_checkpoint_extra(nlohmann::json extra) { checkpoint_extra_ = std::move(extra); }
  /// Writes checkpoint/state.bin now, to go on at segment `next_segment`
  /// of the trajectory being run (when checkpoints are on, --checkpoint-every > 0).
  void save_checkpoint(std::size_t next_segment);
  /// The same, written on the checkpoint writer's thread while the run goes
  /// on; on disk by the next checkpoint, finish() or a stop.
  void queue_checkpoint(std::size_t next_segment);
  /// Runs segments [first, end) of `traj`, whose time origin is `t0` [s sim].
  /// Writes a checkpoint every --checkpoint-every strokes when `checkpoints`.
  /// Returns false when --stop-after cut the run. Throws RuntimeFailure
  /// naming the stroke when the twin fails, Interrupted after SIGINT/SIGTERM
  /// (with a checkpoint at the segment reached when `checkpoints`).
  bool run(const sim::TwinTrajectory& traj, std::size_t first, double t0, bool checkpoints);
  /// A stop between trajectories: ends the progress bar and abandons the
  /// partial video (stops ffmpeg, removes its temporary).
  void abandon_video();
  /// Closes the video, writes painted.png, canvas.png, scene.xml, joints.csv; returns the
  /// execution report (not yet written). Same inputs, same report: no wall times.
  nlohmann::json finish(const nlohmann::json& inputs);
  /// Wall times of the run (timings.json), after finish().
  nlohmann::json timings() const;

 private:
  ExecuteCli cli_;
  std::string command_;
  std::filesystem::path out_;
  sim::Twin twin_;
  std::unique_ptr<sim::VideoWriter> video_;
  std::FILE* log_file_{nullptr};
  std::vector<std::string> pending_log_;  // lines noted before open_outputs()
  std::string joints_csv_;                 // joints.csv as recorded so far (rows of sim time and arm joints)
  long joint_rows_{0};
  std::size_t checkpoint_joints_bytes_{0};  // of joints_csv_ in checkpoint/joints.csv by this process (0: none yet)
  nlohmann::json fingerprint_;
  nlohmann::json checkpoint_extra_ = nlohmann::json::object();
  std::string resumed_file_;  // the checkpoint resume() restored, for messages
  double wall_seconds_{0.0};
  // Wall time of the run's own stages (the twin keeps its own): handing
  // frames to ffmpeg (on the twin's video thread), the joint samples, checkpoints.
  double encode_seconds_{0.0}, sample_seconds_{0.0}, checkpoint_seconds_{0.0};
  CheckpointWriter checkpoint_writer_;  // its writes hold copies of what they write
  ProgressBar progress_;
  long total_strokes_;
  std::chrono::steady_clock::time_point start_;
  std::vector<std::string> caption() const;
  /// The wall time of each stage (timings.json "breakdown_s").
  nlohmann::json breakdown() const;
  /// The Newton solver's iterations per step (timings.json "physics_solver").
  nlohmann::json solver_counts() const;
  /// joints.csv as it was at the checkpoint `where` describes (checkpoint/joints.csv).
  void restore_joints(const std::filesystem::path& file, const nlohmann::json& where);
};

}  // namespace sfrida::app
