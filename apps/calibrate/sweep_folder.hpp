#pragma once
/// The sweep folder, the single source of truth of a sweep whatever runs it
/// (docs/calibration.md#the-sweep-folder):
///   DIR/jobs.json        the job table: the grid; per job its values, patched brush spec and arguments
///   DIR/job_NNN/         brush.json, log.txt, calibrate/ (the run folder), done.json or failed.json
///   DIR/slurm/           sbatch scripts, submissions.json, the array tasks' logs
///   DIR/sweep.csv, sweep.json, sweep_iou.png   what `collect` gathered
/// A job is done when its done.json (written atomically, last) is readable.
#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "calibrate/sweep_grid.hpp"

namespace sfrida::app {

struct SweepFolder {
  std::filesystem::path dir;             ///< absolute
  SweepGrid grid;
  std::vector<SweepJob> jobs;
  std::vector<std::string> brush_texts;  ///< per job: its patched `sfrida.brush` file, from the table
};

/// Makes `dir` a sweep folder of `grid`: writes the job table, or, when `dir`
/// already has one, checks it was made from the same grid (InputError naming
/// the folder otherwise; nothing is written then).
SweepFolder plan_sweep(const SweepGrid& grid, const std::filesystem::path& dir);

/// Opens a sweep folder made by plan_sweep (InputError when `dir` has no readable job table).
SweepFolder open_sweep(const std::filesystem::path& dir);

std::filesystem::path job_dir(const SweepFolder& folder, const SweepJob& job);

/// The `sfrida` arguments (after the program) that run the job.
std::vector<std::string> job_arguments(const SweepFolder& folder, const SweepJob& job);

/// The fitted stroke-model parameters a sweep keeps, in sweep.csv's order.
inline constexpr std::array<const char*, 18> kSweepModelFields{
    "width_min", "width_max", "width_gamma", "edge_softness", "opacity", "depletion", "length_gain", "length_offset",
    "bend_gain", "start_offset", "start_depth", "end_depth", "depth_lead",
    "touchdown_width", "touchdown_length", "liftoff_width", "liftoff_length", "trail_length"};

/// Held-out scores and the fitted model of a finished job (from its report.json).
struct SweepScores {
  double iou_before{}, iou_after{}, soft_iou_before{}, soft_iou_after{}, ssim_before{}, ssim_after{};
  std::vector<std::pair<std::string, double>> model_after;  ///< the fitted parameters (kSweepModelFields), by name
};

enum class JobStatus { done, failed, pending };
/// "done", "failed", "pending" (never run, cancelled or killed mid-way).
std::string_view to_word(JobStatus status);

/// What the folder says about one job.
struct JobRecord {
  JobStatus status{JobStatus::pending};
  int exit_code{-1};      ///< of the calibrate process (-1: killed by a signal, or not run)
  double seconds{};       ///< wall time of the process
  double started_at{};    ///< Unix time the process started [s]
  std::string error;      ///< failed jobs: the last line of log.txt
  std::string slurm_job;  ///< "12_3" (array job _ task) when a Slurm task ran it, else empty
  SweepScores scores;     ///< done jobs
};

/// From the job's markers: done.json, else failed.json, else pending.
JobRecord read_job_record(const SweepFolder& folder, const SweepJob& job);

/// Every job's record, in grid order.
std::vector<JobRecord> read_job_records(const SweepFolder& folder);

/// Writes done.json (after reading the job's report.json) or failed.json.
/// A report that cannot be read turns a done job into a failed one.
JobRecord write_job_marker(const SweepFolder& folder, const SweepJob& job, JobRecord record);

/// Removes a failed job's marker before it runs again.
void clear_job_marker(const SweepFolder& folder, const SweepJob& job);

/// The last non-empty line of a log file ("" when there is none).
std::string last_log_line(const std::filesystem::path& log);

}  // namespace sfrida::app
