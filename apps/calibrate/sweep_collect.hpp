#pragma once
/// Gathers what a sweep folder holds into sweep.csv, sweep.json and
/// sweep_iou.png (docs/calibration.md#what-a-sweep-writes).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibrate/sweep_folder.hpp"

namespace sfrida::app {

struct SweepTally {
  std::size_t done{}, failed{}, pending{};
  std::optional<std::size_t> best;  ///< the done job with the highest held-out soft IoU after calibration
};

SweepTally tally_sweep(const std::vector<JobRecord>& records);

/// sweep.csv's text: a header and one row per job, in grid order.
std::string sweep_csv(const SweepFolder& folder, const std::vector<JobRecord>& records);

/// "job_003 (bristle_stiffness = 0.012, tuft_length = 0.022)".
std::string describe_job(const SweepFolder& folder, const SweepJob& job);

/// Writes DIR/sweep.csv, sweep.json and sweep_iou.png (each atomically) from
/// the records; sweep.json carries `provenance` (of the command that collected) when given.
SweepTally collect_sweep(const SweepFolder& folder, const std::vector<JobRecord>& records,
                         const nlohmann::json& provenance = nullptr);

}  // namespace sfrida::app
