#include "calibrate/sweep_local.hpp"

#include <sys/wait.h>

#include <cerrno>
#include <csignal>
#include <map>
#include <stdexcept>

#include "calibrate/sweep_process.hpp"
#include "common/stop_signal.hpp"

namespace sfrida::app {

std::vector<JobRecord> run_local_sweep(const SweepFolder& folder, const LocalSweepOptions& options,
                                       const SweepProgress& progress) {
  if (options.jobs < 1) throw std::logic_error("run_local_sweep: jobs must be at least 1");
  std::vector<JobRecord> records = read_job_records(folder);
  std::vector<std::size_t> pending;
  for (std::size_t k = 0; k < records.size(); ++k) {
    if (records[k].status == JobStatus::done) {
      if (progress) progress(folder.jobs[k], records[k], false);
    } else {
      pending.push_back(k);
    }
  }
  std::map<pid_t, std::pair<std::size_t, JobLaunch>> running;
  std::size_t next = 0;
  while (next < pending.size() || !running.empty()) {
    if (const int signal = stop_signal(); signal != 0) {
      // docs/reliability.md#signals: the running jobs are stopped and left
      // without a marker (pending: a rerun runs them again, and only them).
      for (const auto& [pid, job] : running) ::kill(pid, SIGTERM);
      for (const auto& [pid, job] : running) {
        int ignored = 0;
        while (::waitpid(pid, &ignored, 0) < 0 && errno == EINTR) {
        }
      }
      throw Interrupted(signal, "stopped by " + signal_name(signal) + " with " + std::to_string(running.size()) +
                                    " job(s) running; rerun the same command to finish the sweep");
    }
    while (next < pending.size() && static_cast<int>(running.size()) < options.jobs) {
      const std::size_t k = pending[next++];
      if (progress) progress(folder.jobs[k], JobRecord{}, true);
      const JobLaunch launch = start_job(folder, folder.jobs[k], options.exe);
      if (launch.pid < 0) {
        records[k] = finish_job(folder, folder.jobs[k], launch, 0, "");
        if (progress) progress(folder.jobs[k], records[k], false);
        continue;
      }
      running.emplace(launch.pid, std::make_pair(k, launch));
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;  // a signal: looked at above
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const auto [k, launch] = it->second;
    running.erase(it);
    // Stopped (it may have died of the same Ctrl-C), or killed by SIGTERM/SIGINT: no marker, it runs again.
    if (stop_signal() != 0 || stop_signal_of(status) != 0) {
      if (progress) progress(folder.jobs[k], records[k], false);
      continue;
    }
    records[k] = finish_job(folder, folder.jobs[k], launch, status, "");
    if (progress) progress(folder.jobs[k], records[k], false);
  }
  return records;
}

}  // namespace sfrida::app
