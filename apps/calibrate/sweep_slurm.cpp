#include "calibrate/sweep_slurm.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "calibrate/sweep_process.hpp"
#include "common/stop_signal.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/json_io.hpp"

extern char** environ;

namespace sfrida::app {
namespace {

namespace fs = std::filesystem;

struct Captured {
  int status{-1};  ///< exit status; -1 when it could not run or was killed
  std::string out, err;
};

/// Runs a program (searched on PATH) and captures its stdout and stderr.
Captured capture(const std::vector<std::string>& args) {
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0) return {};
  if (::pipe(err_pipe) != 0) {
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    return {};
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err_pipe[1], 2);
  posix_spawn_file_actions_addclose(&fa, out_pipe[0]);
  posix_spawn_file_actions_addclose(&fa, err_pipe[0]);
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  Captured c;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&c.out, &c.err};
  int open = rc == 0 ? 2 : 0;
  while (open > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[i]->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        fds[i].fd = -1;
        --open;
      }
    }
  }
  ::close(out_pipe[0]);
  ::close(err_pipe[0]);
  if (rc != 0) return c;
  int ws = 0;
  while (::waitpid(pid, &ws, 0) < 0 && errno == EINTR) {
  }
  c.status = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
  return c;
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  const auto p = s.find_first_not_of(" \n");
  return p == std::string::npos ? "" : s.substr(p);
}

std::string last_line_of(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (!trim(line).empty()) last = trim(line);
  return last;
}

/// Single quotes for /bin/sh.
std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

fs::path slurm_dir(const SweepFolder& f) { return f.dir / "slurm"; }

nlohmann::json submission_json(const SlurmSubmission& s) {
  return {{"job_id", s.job_id},   {"array", s.array},   {"tasks", s.tasks},
          {"per_task", s.per_task}, {"submitted_at", s.submitted_at}, {"script", s.script.string()}};
}

/// "12_3" or "12_[4-7%2]" (a pending remainder) into task ids; empty for other ids.
std::vector<std::size_t> tasks_of_id(const std::string& id, const std::string& job_id) {
  std::vector<std::size_t> out;
  if (id.rfind(job_id + "_", 0) != 0) return out;
  std::string rest = id.substr(job_id.size() + 1);
  if (!rest.empty() && rest.front() == '[') {
    rest = rest.substr(1, rest.find(']') == std::string::npos ? std::string::npos : rest.find(']') - 1);
    rest = rest.substr(0, rest.find('%'));
  }
  std::istringstream in(rest);
  for (std::string part; std::getline(in, part, ',');) {
    const auto dash = part.find('-');
    char* end = nullptr;
    const unsigned long lo = std::strtoul(part.c_str(), &end, 10);
    if (end == part.c_str()) continue;
    const unsigned long hi = dash == std::string::npos ? lo : std::strtoul(part.c_str() + dash + 1, nullptr, 10);
    for (unsigned long t = lo; t <= hi && t - lo < 100000; ++t) out.push_back(t);
  }
  return out;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string part; std::getline(in, part, sep);) out.push_back(trim(part));
  return out;
}

/// sacct -X -P: "12_3|FAILED|1:0".
std::optional<SlurmQuery> from_sacct(const std::string& job_id) {
  const Captured c = capture({"sacct", "-j", job_id, "-X", "-n", "-P", "-o", "JobID,State,ExitCode"});
  if (c.status != 0) return std::nullopt;
  SlurmQuery q{"sacct", {}};
  std::istringstream in(c.out);
  for (std::string line; std::getline(in, line);) {
    const auto f = split(line, '|');
    if (f.size() < 3) continue;
    const std::string state = f[1].substr(0, f[1].find(' '));  // "CANCELLED by 0"
    int code = 0, sig = 0;
    std::sscanf(f[2].c_str(), "%d:%d", &code, &sig);
    for (std::size_t t : tasks_of_id(f[0], job_id)) q.tasks.push_back({t, state, code, sig});
  }
  return q;
}

/// squeue --array --states=all: "12_3|FAILED|256" (the exit code field is the wait status).
std::optional<SlurmQuery> from_squeue(const std::string& job_id) {
  const Captured c = capture({"squeue", "--jobs=" + job_id, "--array", "--states=all", "--noheader", "--Format",
                              "JobArrayID:|,State:|,exit_code:"});
  SlurmQuery q{"squeue", {}};
  if (c.status != 0) {
    // A job that finished more than MinJobAge ago is forgotten: Slurm says so.
    if (c.err.find("Invalid job id") != std::string::npos) return q;
    return std::nullopt;
  }
  std::istringstream in(c.out);
  for (std::string line; std::getline(in, line);) {
    const auto f = split(line, '|');
    if (f.size() < 3) continue;
    const int ws = std::atoi(f[2].c_str());
    const int code = (ws >> 8) & 0xff, sig = ws & 0x7f;
    for (std::size_t t : tasks_of_id(f[0], job_id)) q.tasks.push_back({t, f[1], code, sig});
  }
  return q;
}

}  // namespace

fs::path find_program(const std::string& name) {
  if (name.empty()) return {};
  auto executable = [](const fs::path& p) { return fs::is_regular_file(p) && ::access(p.c_str(), X_OK) == 0; };
  if (name.find('/') != std::string::npos) return executable(name) ? fs::path(name) : fs::path();
  const char* path = std::getenv("PATH");
  std::istringstream in(path ? path : "");
  for (std::string dir; std::getline(in, dir, ':');)
    if (!dir.empty() && executable(fs::path(dir) / name)) return fs::path(dir) / name;
  return {};
}

void check_slurm_options(const SlurmOptions& o) {
  if (o.per_task < 1) throw InputError("sfrida sweep", "--per-task = " + std::to_string(o.per_task), "must be at least 1");
  if (o.max_running < 1)
    throw InputError("sfrida sweep", "--max-running = " + std::to_string(o.max_running), "must be at least 1");
  static const char* kOwn[] = {"--array", "-a", "--output", "-o", "--error", "-e", "--parsable", "--wait", "-W"};
  for (const auto& a : o.sbatch_args) {
    if (a.size() < 2 || a.front() != '-' || a.find('\n') != std::string::npos)
      throw InputError("sfrida sweep", "--sbatch-arg = " + a, "must be one sbatch option, e.g. --partition=debug");
    const std::string name = a.substr(0, a.find('='));
    for (const char* own : kOwn)
      if (name == own || (name.size() > 2 && name[1] != '-' && name.substr(0, 2) == own))
        throw InputError("sfrida sweep", "--sbatch-arg = " + a, "is set by the sweep itself");
  }
  if (find_program(o.sbatch).empty())
    throw InputError("sfrida sweep", "--sbatch = " + o.sbatch,
                     "no such program on PATH (is Slurm installed? Debian: apt-get install slurm-client)");
}

std::vector<std::size_t> tasks_to_run(const std::vector<JobRecord>& records, int per_task) {
  std::vector<std::size_t> tasks;
  const auto m = static_cast<std::size_t>(per_task);
  for (std::size_t k = 0; k < records.size(); ++k)
    if (records[k].status != JobStatus::done && (tasks.empty() || tasks.back() != k / m)) tasks.push_back(k / m);
  return tasks;
}

std::string array_spec(const std::vector<std::size_t>& tasks, int max_running) {
  std::string s;
  for (std::size_t i = 0; i < tasks.size();) {
    std::size_t j = i;
    while (j + 1 < tasks.size() && tasks[j + 1] == tasks[j] + 1) ++j;
    if (!s.empty()) s += ",";
    s += std::to_string(tasks[i]);
    if (j > i) {
      s += '-';  // appended, not "-" + ...: GCC 12 warns falsely (-Wrestrict) on that
      s += std::to_string(tasks[j]);
    }
    i = j + 1;
  }
  s += '%';
  s += std::to_string(max_running);
  return s;
}

fs::path task_log(const SweepFolder& folder, const std::string& job_id, std::size_t task) {
  return slurm_dir(folder) / ("task_" + job_id + "_" + std::to_string(task) + ".log");
}

std::string sbatch_script(const SweepFolder& folder, const SlurmOptions& o, const std::string& array) {
  std::string s = "#!/bin/sh\n";
  s += "# Written by `sfrida sweep --backend slurm` (docs/calibration.md#running-on-a-slurm-cluster):\n";
  s += "# " + std::to_string(folder.jobs.size()) + " grid points, " + std::to_string(o.per_task) +
       " per array task; each task runs the jobs of its slice that have no done marker.\n";
  s += "#SBATCH --job-name=sfrida-sweep\n";
  s += "#SBATCH --output=" + (slurm_dir(folder) / "task_%A_%a.log").string() + "\n";
  s += "#SBATCH --array=" + array + "\n";
  for (const auto& a : o.sbatch_args) s += "#SBATCH " + a + "\n";
  s += "exec " + shell_quoted(o.exe.string()) + " sweep --run-task " + shell_quoted(folder.dir.string()) +
       " --task \"$SLURM_ARRAY_TASK_ID\" --per-task " + std::to_string(o.per_task) + "\n";
  return s;
}

std::vector<SlurmSubmission> read_submissions(const SweepFolder& folder) {
  const fs::path p = slurm_dir(folder) / "submissions.json";
  std::vector<SlurmSubmission> out;
  if (!fs::exists(p)) return out;
  const auto j = parse_json_file(p);
  try {
    for (const auto& s : j.at("submissions"))
      out.push_back({s.at("job_id").get<std::string>(), s.at("array").get<std::string>(),
                     s.at("tasks").get<std::size_t>(), s.at("per_task").get<int>(), s.at("submitted_at").get<double>(),
                     s.at("script").get<std::string>()});
  } catch (const nlohmann::json::exception& e) {
    throw InputError(p.string(), "submissions", std::string("is not a submission list (") + e.what() + ")");
  }
  return out;
}

bool slurm_state_active(const std::string& state) {
  for (const char* s : {"PENDING", "RUNNING", "CONFIGURING", "COMPLETING", "SUSPENDED", "REQUEUED", "RESIZING",
                        "SIGNALING", "STAGE_OUT", "REQUEUE_HOLD", "REQUEUE_FED"})
    if (state == s) return true;
  return false;
}

std::optional<SlurmQuery> query_slurm_job(const std::string& job_id) {
  auto q = from_sacct(job_id);
  if (!q) q = from_squeue(job_id);
  if (q)
    std::sort(q->tasks.begin(), q->tasks.end(),
              [](const SlurmTaskState& a, const SlurmTaskState& b) { return a.task < b.task; });
  return q;
}

std::optional<SlurmSubmission> submit_sweep(const SweepFolder& folder, const SlurmOptions& o) {
  const auto earlier = read_submissions(folder);
  for (const auto& s : earlier) {
    const auto q = query_slurm_job(s.job_id);
    if (!q) continue;
    for (const auto& t : q->tasks)
      if (slurm_state_active(t.state))
        throw InputError(folder.dir.string(), "",
                         "Slurm job " + s.job_id + " of this sweep still has tasks " + t.state +
                             " (wait for it, or scancel " + s.job_id + ", then resubmit)");
  }
  const auto tasks = tasks_to_run(read_job_records(folder), o.per_task);
  if (tasks.empty()) return std::nullopt;
  SlurmSubmission sub;
  sub.array = array_spec(tasks, o.max_running);
  sub.tasks = tasks.size();
  sub.per_task = o.per_task;
  ensure_output_dir(slurm_dir(folder));
  sub.script = slurm_dir(folder) / ("submit_" + std::to_string(earlier.size()) + ".sbatch");
  write_file_atomic(sub.script, sbatch_script(folder, o, sub.array));
  sub.submitted_at = unix_now();
  const Captured c = capture({o.sbatch, "--parsable", sub.script.string()});
  if (c.status != 0)
    throw RuntimeFailure("sbatch refused " + sub.script.string() + ": " +
                         (last_line_of(c.err).empty() ? "exit " + std::to_string(c.status) : last_line_of(c.err)));
  sub.job_id = last_line_of(c.out);
  sub.job_id = sub.job_id.substr(0, sub.job_id.find(';'));  // "id;cluster" on multi-cluster sites
  if (sub.job_id.empty() || sub.job_id.find_first_not_of("0123456789") != std::string::npos)
    throw RuntimeFailure("sbatch --parsable printed no job id: " + c.out);
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : earlier) list.push_back(submission_json(s));
  list.push_back(submission_json(sub));
  write_json_atomic(slurm_dir(folder) / "submissions.json",
                    {{"format", "sfrida.sweep_submissions"}, {"version", 1}, {"submissions", list}});
  return sub;
}

void wait_for_submission(const SlurmSubmission& sub, double poll_seconds,
                         const std::function<void(const SlurmQuery&)>& on_poll) {
  int silent = 0;
  for (;;) {
    const auto q = query_slurm_job(sub.job_id);
    if (!q) {
      // A controller restarting answers again within seconds; a minute of silence is a failure.
      if (++silent * poll_seconds > 60.0)
        throw RuntimeFailure("Slurm does not answer about job " + sub.job_id + " (squeue and sacct failed)");
    } else {
      silent = 0;
      if (on_poll) on_poll(*q);
      const bool active = std::any_of(q->tasks.begin(), q->tasks.end(),
                                      [](const SlurmTaskState& t) { return slurm_state_active(t.state); });
      if (!active) return;
    }
    if (const int signal = stop_signal(); signal != 0)
      throw Interrupted(signal, "stopped waiting by " + signal_name(signal) + "; Slurm job " + sub.job_id +
                                    " goes on (sfrida sweep --status DIR, or scancel " + sub.job_id + ")");
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_seconds));
  }
}

namespace {

/// One job of an array task. A stop request (scancel sends SIGTERM) stops the
/// job and leaves it without a marker, so a resubmission runs it again.
JobRecord run_task_job(const SweepFolder& folder, const SweepJob& job, const fs::path& exe,
                       const std::string& slurm_job) {
  const JobLaunch launch = start_job(folder, job, exe);
  int status = 0;
  if (launch.pid >= 0)
    while (::waitpid(launch.pid, &status, 0) < 0) {
      if (errno != EINTR) break;
      if (const int signal = stop_signal(); signal != 0) {
        ::kill(launch.pid, SIGTERM);
        while (::waitpid(launch.pid, &status, 0) < 0 && errno == EINTR) {
        }
        break;
      }
    }
  // scancel signals every process of the task: the job may have died of it
  // before this process saw its own signal. Either way: stopped, not failed.
  int signal = stop_signal();
  if (signal == 0 && launch.pid >= 0) signal = stop_signal_of(status);
  if (signal != 0)
    throw Interrupted(signal, "stopped by " + signal_name(signal) + " in " + job.name +
                                  "; resubmit the sweep to run the jobs without done.json");
  return finish_job(folder, job, launch, status, slurm_job);
}

}  // namespace

SlurmTiming slurm_timing(const std::vector<JobRecord>& records, const SlurmSubmission& sub) {
  std::map<std::string, std::pair<double, double>> spans;  // task id -> first start, last end
  const std::string prefix = sub.job_id + "_";
  for (const auto& r : records) {
    if (r.status == JobStatus::pending || r.slurm_job.rfind(prefix, 0) != 0) continue;
    auto [it, fresh] = spans.try_emplace(r.slurm_job, r.started_at, r.started_at + r.seconds);
    if (!fresh) {
      it->second.first = std::min(it->second.first, r.started_at);
      it->second.second = std::max(it->second.second, r.started_at + r.seconds);
    }
  }
  std::vector<std::pair<double, double>> by_start;
  for (const auto& [id, span] : spans) by_start.push_back(span);
  std::sort(by_start.begin(), by_start.end());
  const auto pct = sub.array.rfind('%');
  const std::size_t k = pct == std::string::npos ? by_start.size() : std::stoul(sub.array.substr(pct + 1));
  SlurmTiming t;
  t.tasks = by_start.size();
  std::vector<double> ends;
  for (std::size_t i = 0; i < by_start.size(); ++i) {
    const auto [start, end] = by_start[i];
    t.submit_to_last_end = std::max(t.submit_to_last_end, end - sub.submitted_at);
    if (i < k) {
      t.submit_to_start.push_back(start - sub.submitted_at);
    } else {
      // The (i-k+1)-th task to end freed the slot this one took.
      std::vector<double> e;
      for (std::size_t j = 0; j < i; ++j) e.push_back(by_start[j].second);
      std::sort(e.begin(), e.end());
      t.slot_to_start.push_back(start - e[i - k]);
    }
  }
  return t;
}

std::vector<std::pair<SweepJob, JobRecord>> run_sweep_task(const SweepFolder& folder, std::size_t task, int per_task,
                                                           const fs::path& exe, const std::string& slurm_job) {
  if (per_task < 1) throw InputError("sfrida sweep", "--per-task = " + std::to_string(per_task), "must be at least 1");
  const auto m = static_cast<std::size_t>(per_task);
  const std::size_t tasks = (folder.jobs.size() + m - 1) / m;
  if (task >= tasks)
    throw InputError("sfrida sweep", "--task = " + std::to_string(task),
                     "the sweep has tasks 0.." + std::to_string(tasks - 1) + " with --per-task " +
                         std::to_string(per_task));
  std::vector<std::pair<SweepJob, JobRecord>> out;
  for (std::size_t k = task * m; k < std::min(folder.jobs.size(), (task + 1) * m); ++k) {
    const auto& job = folder.jobs[k];
    JobRecord r = read_job_record(folder, job);
    throw_if_stopped("before " + job.name);
    if (r.status != JobStatus::done) r = run_task_job(folder, job, exe, slurm_job);
    out.emplace_back(job, r);
  }
  return out;
}

}  // namespace sfrida::app
