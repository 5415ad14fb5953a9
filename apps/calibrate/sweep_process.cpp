#include "calibrate/sweep_process.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <chrono>
#include <vector>

#include "sfrida/core/atomic_file.hpp"

namespace sfrida::app {
namespace {

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

double steady_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

std::filesystem::path self_executable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path("/proc/self/exe") : p;
}

JobLaunch start_job(const SweepFolder& folder, const SweepJob& job, const std::filesystem::path& exe) {
  const auto dir = job_dir(folder, job);
  ensure_output_dir(dir);
  clear_job_marker(folder, job);
  write_file_atomic(dir / "brush.json", folder.brush_texts[job.index]);
  std::vector<std::string> args{exe.string()};
  const auto rest = job_arguments(folder, job);
  args.insert(args.end(), rest.begin(), rest.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = (dir / "log.txt").string();
  JobLaunch launch{-1, unix_now(), steady_now()};
  const pid_t parent = ::getpid();
  launch.pid = ::fork();
  if (launch.pid == 0) {
    // The job dies with the sweep (docs/reliability.md#signals): a SIGKILLed
    // sweep must not leave a job running that its rerun starts again, both
    // writing one folder. Only async-signal-safe calls until exec.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the sweep died before the prctl
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || ::dup2(in, 0) < 0 || ::dup2(out, 1) < 0 || ::dup2(out, 2) < 0) ::_exit(127);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return launch;  // pid -1: fork failed
}

JobRecord finish_job(const SweepFolder& folder, const SweepJob& job, const JobLaunch& launch, int wait_status,
                     const std::string& slurm_job) {
  JobRecord r;
  r.started_at = launch.started_at;
  r.seconds = steady_now() - launch.steady_start;
  r.slurm_job = slurm_job;
  if (launch.pid < 0) {
    r.status = JobStatus::failed;
    r.error = "cannot start " + self_executable().string();
    return write_job_marker(folder, job, r);
  }
  r.exit_code = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : -1;
  r.status = r.exit_code == 0 ? JobStatus::done : JobStatus::failed;
  if (r.status == JobStatus::failed) {
    r.error = last_log_line(job_dir(folder, job) / "log.txt");
    if (WIFSIGNALED(wait_status))
      r.error = "killed by signal " + std::to_string(WTERMSIG(wait_status)) + (r.error.empty() ? "" : ": " + r.error);
  }
  return write_job_marker(folder, job, r);
}

int stop_signal_of(int wait_status) {
  const auto is_stop = [](int signal) { return signal == SIGTERM || signal == SIGINT; };
  if (WIFSIGNALED(wait_status) && is_stop(WTERMSIG(wait_status))) return WTERMSIG(wait_status);
  // `sfrida calibrate` stops cleanly on them and exits 128 + signal.
  if (WIFEXITED(wait_status) && is_stop(WEXITSTATUS(wait_status) - 128)) return WEXITSTATUS(wait_status) - 128;
  return 0;
}

}  // namespace sfrida::app
