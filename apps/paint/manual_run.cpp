// `sfrida paint --painter manual`: the batch loop of FRIDA with a person or
// another program doing the painting (docs/calibration.md#photos-of-a-real-canvas).
#include "paint/manual_run.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include "common/cli_common.hpp"
#include "common/stop_signal.hpp"
#include "sfrida/calibration/batch_painting.hpp"
#include "sfrida/calibration/photo_painter.hpp"
#include "sfrida/capture/photo_folder.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/report.hpp"
#include "sfrida/motion/joint_trajectory.hpp"
#include "sfrida/motion/painting_routine.hpp"
#include "sfrida/motion/trajectory_export.hpp"
#include "sfrida/motion/trajectory_file.hpp"

namespace sfrida::app {
namespace {

namespace fs = std::filesystem;

// The rate of the batch trajectories: that of `sfrida trajectory`'s default.
constexpr double kTrajectoryRate = sim::XarmServoLimits::max_rate_hz;  // [Hz]
constexpr double kPollSeconds = 0.5;       // between two looks for a photo

std::string registered_name(int batch) { return "batch" + std::to_string(batch) + "_registered.png"; }

std::string describe_photo(int k) {
  return k == 0 ? "the photo of the blank canvas, all four markers in view, before batch 1"
                : "the photo of the canvas after batch " + std::to_string(k);
}

// The person's side of each batch: the files to run, and the photos.
class ManualPainter : public sim::CanvasPainter {
 public:
  ManualPainter(const ManualBatchOptions& options, const planner::Plan& plan, const sim::TwinConfig& config,
                sim::PhotoFolder folder)
      : options_(options), plan_(plan), config_(config), folder_(std::move(folder)) {}

  void paint(std::span<const planner::Stroke> strokes) override {
    ++batch_;
    planner::Plan batch = plan_;
    batch.strokes.assign(strokes.begin(), strokes.end());
    const std::string stem = "batch" + std::to_string(batch_);
    const fs::path out = options_.out;
    planner::write_plan(out / (stem + "_plan.json"), batch);
    sim::JointVector home(config_.robot.dof());
    for (int j = 0; j < config_.robot.dof(); ++j) home[j] = config_.home[static_cast<std::size_t>(j)];
    // The routine of `sfrida trajectory` (docs/trajectory.md): dip, stroke, clean, home to home.
    const sim::PaintingRoutine routine =
        sim::build_painting_routine(batch, config_.robot, config_.layout, config_.brush, home, {});
    sim::TrajectoryFile file = sim::sample_trajectory(routine.trajectory, config_.robot, kTrajectoryRate);
    file.plan = stem + "_plan.json";
    file.strokes = routine.strokes;
    file.dips = routine.dips;
    file.cleanings = routine.cleanings;
    sim::write_trajectory(out / (stem + "_trajectory.json"), file);
    batches_.push_back({{"first_stroke", first_stroke_},
                        {"end_stroke", first_stroke_ + strokes.size()},
                        {"plan", stem + "_plan.json"},
                        {"trajectory", stem + "_trajectory.json"},
                        {"trajectory_duration_s", routine.trajectory.duration()}});
    std::fprintf(stderr, "paint: batch %d of %d (strokes %zu..%zu): run %s (its plan: %s)\n", batch_,
                 options_.batches, first_stroke_, first_stroke_ + strokes.size() - 1,
                 (out / (stem + "_trajectory.json")).c_str(), (out / (stem + "_plan.json")).c_str());
    first_stroke_ += strokes.size();
  }

  Image photograph() override { return folder_.next(); }
  std::string describe() const override { return "manual"; }
  nlohmann::json& batches() { return batches_; }
  const sim::PhotoFolder& folder() const { return folder_; }

 private:
  ManualBatchOptions options_;
  planner::Plan plan_;  // palette and canvas
  const sim::TwinConfig& config_;
  sim::PhotoFolder folder_;
  int batch_{0};
  std::size_t first_stroke_{0};
  nlohmann::json batches_ = nlohmann::json::array();
};

// Waiting in the run folder (no --photos) prompts on stderr; either way a
// photo still missing at the end names the file and how to go on.
sim::PhotoWait photo_wait(const ManualCli& cli) {
  sim::PhotoWait wait;
  wait.poll_s = kPollSeconds;
  wait.timeout_s = cli.photos.empty() ? cli.wait_s : 0.0;
  wait.on_wait = [timeout = wait.timeout_s](int k, const fs::path& path) {
    std::fprintf(stderr, "paint: waiting for %s: %s (PNG or JPEG; up to %s s, --wait)\n", path.c_str(),
                 describe_photo(k).c_str(), format_number(timeout).c_str());
  };
  wait.on_poll = [] { throw_if_stopped("while waiting for a photo"); };
  wait.missing_hint = [](int k) {
    return describe_photo(k) +
           ". Take it, then run the same command again: the run is deterministic and re-makes the batches before "
           "it from the photos already taken (with --photos DIR it reads them without waiting)";
  };
  return wait;
}

}  // namespace

void add_manual_options(CLI::App* cmd, ManualCli& cli) {
  const std::string g = "Real canvas";
  cmd->add_option("--painter", cli.painter,
                  "twin (the MuJoCo twin paints) or manual (a person or a real robot paints each batch from "
                  "batchK_trajectory.json and photographs the canvas: photo_00.png blank, photo_KK.png after batch K)")
      ->capture_default_str()
      ->group(g);
  cmd->add_option("--photos", cli.photos,
                  "with --painter manual: read the photos from DIR, no waiting (a missing one: exit 2 naming it)")
      ->group(g);
  cmd->add_option("--wait", cli.wait_s,
                  "with --painter manual and no --photos: seconds to wait for each photo in the run folder, " +
                      ManualCli::wait.help())
      ->capture_default_str()
      ->group(g);
}

void check_manual_options(const ManualCli& cli, long long batches) {
  const std::string who = "sfrida paint";
  if (cli.painter != "twin" && cli.painter != "manual")
    throw InputError(who, "--painter = " + cli.painter, "must be twin or manual");
  require_in_range(cli.wait_s, ManualCli::wait, who, "--wait");
  if (cli.painter == "twin") {
    if (!cli.photos.empty()) throw InputError(who, "--photos = " + cli.photos, "goes with --painter manual only");
    return;
  }
  if (batches < 1) throw InputError(who, "--batches = " + std::to_string(batches), "must be at least 1");
  if (!cli.photos.empty() && !fs::is_directory(cli.photos))
    throw InputError(who, "--photos = " + cli.photos, "is not a folder");
}

std::pair<nlohmann::json, planner::Plan> paint_manually(const ManualCli& cli, const ManualBatchOptions& options,
                                                        const planner::Plan& plan, const sim::TwinConfig& config,
                                                        const PlanSetup& setup) {
  const fs::path out = options.out;
  const fs::path photos = cli.photos.empty() ? out : fs::path(cli.photos);
  ManualPainter painter(options, plan, config, sim::PhotoFolder(photos, photo_wait(cli)));
  sim::BatchPaintingOptions batch_options;
  batch_options.batches = options.batches;
  batch_options.replan_iterations = options.replan_iterations;
  batch_options.photograph_last = true;  // the finished canvas: canvas.png
  // Each registered photo is written as it comes; the last one, of the
  // finished canvas, is kept for canvas.png and painted.png.
  Image last_photo, last_registered;
  sim::BatchPaintingHooks hooks;
  hooks.photographed = [&](int, const Image& photo) { last_photo = photo; };
  hooks.registered = [&](int batch, const Image& registered) {
    write_png(out / registered_name(batch), registered);
    last_registered = registered;
  };
  const sim::BatchPaintingResult res =
      sim::paint_in_batches(painter, plan, setup.objective, setup.model, setup.options, batch_options, hooks);
  nlohmann::json& batches = painter.batches();
  for (std::size_t k = 0; k < batches.size() && k < res.markers_found.size(); ++k) {
    const std::string name = registered_name(static_cast<int>(k) + 1);
    batches[k]["photo"] = painter.folder().path_of(static_cast<int>(k) + 1).filename().string();
    batches[k]["registered_photo"] = name;
    batches[k]["markers_found"] = res.markers_found[k];
  }
  write_png(out / "painted.png", last_photo);
  write_png(out / "canvas.png", last_registered);
  nlohmann::json report = report_header("paint");
  report["painter"] = "manual";
  report["photos"] = photos.string();
  report["batches"] = {{"count", batches.size()}, {"replan_iterations", options.replan_iterations}, {"list", batches}};
  report["outputs"] = {{"painted", "painted.png"}, {"canvas", "canvas.png"}, {"report", "report.json"},
                       {"timings", "timings.json"}};
  return {std::move(report), res.executed};
}

}  // namespace sfrida::app
