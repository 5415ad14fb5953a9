#pragma once
/// One sweep job as a child process: `sfrida calibrate` with the job's
/// arguments, its output in job_NNN/log.txt; the same for every backend
/// (docs/calibration.md#the-sweep-folder).
#include <sys/types.h>

#include <filesystem>
#include <string>

#include "calibrate/sweep_folder.hpp"

namespace sfrida::app {

/// The running sfrida program, resolved (a Slurm task runs the same binary).
std::filesystem::path self_executable();

struct JobLaunch {
  pid_t pid{-1};          ///< -1: the process could not be started
  double started_at{};    ///< Unix time [s]
  double steady_start{};  ///< monotonic clock [s], for the wall time
};

/// Writes brush.json from the job table, removes an old failed marker, and
/// starts the job's calibrate process, which dies with this one (PR_SET_PDEATHSIG).
JobLaunch start_job(const SweepFolder& folder, const SweepJob& job, const std::filesystem::path& exe);

/// After the process ended with `wait_status` (waitpid's): writes the job's
/// marker and returns its record. `slurm_job` is recorded in the marker.
JobRecord finish_job(const SweepFolder& folder, const SweepJob& job, const JobLaunch& launch, int wait_status,
                     const std::string& slurm_job);

/// The stop request (SIGTERM or SIGINT: scancel, Ctrl-C, kill) that ended a
/// job, from its wait status: killed by it, or stopped cleanly by it (exit
/// 128 + signal); 0 for any other end. A stopped job gets no marker.
int stop_signal_of(int wait_status);


}  // namespace sfrida::app
