#pragma once
/// `sfrida paint --painter manual`: FRIDA's batch loop with a person or
/// another program in the middle (docs/calibration.md#photos-of-a-real-canvas).
/// For each batch the run folder gets its plan (batchK_plan.json) and the
/// painting routine's joint trajectory (batchK_trajectory.json, sfrida.trajectory
/// v1, as `sfrida trajectory` makes it); the photo of the canvas after it,
/// photo_KK.png, is waited for (or read from --photos DIR), registered through
/// the canvas markers, and the rest is re-planned on it, as the twin's batches are.
#include <string>
#include <utility>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "plan/plan_setup.hpp"
#include "sfrida/core/range.hpp"
#include "sfrida/stroke/plan.hpp"
#include "sfrida/twin/twin.hpp"

namespace sfrida::app {

struct ManualCli {
  std::string painter{"twin"};  ///< twin or manual
  std::string photos;           ///< folder of the photos; empty: wait for them in the run folder
  double wait_s{1800.0};        ///< longest wait for one photo [s]
  static constexpr Range wait{0.0, 604800.0, false};
};

/// Adds --painter, --photos and --wait to `cmd`.
void add_manual_options(CLI::App* cmd, ManualCli& cli);

/// Checks them (InputError naming the option).
void check_manual_options(const ManualCli& cli, long long batches);

struct ManualBatchOptions {
  std::string out;        ///< the run folder (exists)
  int batches{1};
  int replan_iterations{150};
  bool quiet{false};
};

/// The loop. `config` gives the robot (with the brush), the scene and home;
/// no twin is built. Returns the report's execution part (painter, photos,
/// batches) and the plan as finally painted; writes the batch files,
/// batchK_registered.png, canvas.png (the last photo registered) and
/// painted.png (the last photo as taken). A missing photo (after --wait, or
/// at once with --photos) is an InputError naming it and saying how to go on.
std::pair<nlohmann::json, planner::Plan> paint_manually(const ManualCli& cli, const ManualBatchOptions& options,
                                                        const planner::Plan& plan, const sim::TwinConfig& config,
                                                        const PlanSetup& setup);

}  // namespace sfrida::app
