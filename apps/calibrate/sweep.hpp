#pragma once
/// Calibration sweeps over a grid of brush specs (`sfrida.sweep` v1): each
/// job is a separate `sfrida calibrate` process with its own folder; a failed
/// job is reported and does not stop the others; a rerun skips the jobs whose
/// done marker (written atomically, last) exists.
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace sfrida::sim {

/// One axis: a field of the brush spec and the values it takes.
struct SweepAxis {
  std::string field;                    ///< top-level field of the `sfrida.brush` file
  std::vector<nlohmann::json> values;   ///< at least one
};

/// The grid file:
/// {"format": "sfrida.sweep", "version": 1, "brush": "models/brushes/round_8mm.json",
///  "axes": [{"field": "bristle_stiffness", "values": [0.004, 0.012]}, ...],
///  "calibrate_args": ["--grid-size", "2x2x2"]}
/// A relative "brush" path is relative to the grid file's folder, then to the
/// working folder.
struct SweepGrid {
  std::filesystem::path brush;
  std::vector<SweepAxis> axes;
  std::vector<std::string> calibrate_args;
};

/// Strict reader; errors name the file, the field and the value.
SweepGrid read_sweep_grid(const std::filesystem::path& path);

/// One point of the grid.
struct SweepJob {
  std::size_t index{};
  std::string name;                       ///< "job_000"
  std::vector<nlohmann::json> values;     ///< one per axis
  nlohmann::json brush_spec;              ///< the base spec with the values set
};

/// The grid's points, the last axis varying fastest.
std::vector<SweepJob> expand_sweep(const SweepGrid& grid);

enum class JobStatus { done, skipped, failed };
/// "done", "skipped" (finished in an earlier run), "failed".
std::string_view to_word(JobStatus status);

struct SweepJobResult {
  SweepJob job;
  JobStatus status{JobStatus::failed};
  int exit_code{-1};       ///< of the calibrate process (-1: killed by a signal or not started)
  double seconds{};        ///< wall time of the process
  nlohmann::json summary;  ///< held-out means and the fitted model (done jobs)
  std::string error;       ///< last line of the job's log (failed jobs)
};

struct SweepOptions {
  int jobs{1};                                   ///< processes at once (>= 1)
  std::filesystem::path exe{"/proc/self/exe"};   ///< the sfrida program
};

/// Called when a job starts (started = true) and when it ends.
using SweepProgress = std::function<void(const SweepJobResult&, bool started)>;

/// Runs the sweep into `out` (created): out/job_NNN/{brush.json, log.txt,
/// calibrate/ (the calibrate run folder), done.json}, then sweep.csv,
/// sweep.json and sweep_iou.png. Returns one result per job in grid order.
std::vector<SweepJobResult> run_sweep(const SweepGrid& grid, const std::filesystem::path& out,
                                      const SweepOptions& options, const SweepProgress& progress = {});

/// sweep.csv's text: a header and one row per job.
std::string sweep_csv(const SweepGrid& grid, const std::vector<SweepJobResult>& results);

}  // namespace sfrida::sim
