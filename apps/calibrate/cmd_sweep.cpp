// `sfrida sweep`: calibration over a grid of brush specs, on this machine or
// as a Slurm job array; the sweep folder is the single source of truth
// (docs/calibration.md#sfrida-sweep). Thin: option checks, then sweep_*.hpp.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "calibrate/sweep_collect.hpp"
#include "calibrate/sweep_folder.hpp"
#include "calibrate/sweep_local.hpp"
#include "calibrate/sweep_process.hpp"
#include "calibrate/sweep_slurm.hpp"
#include "common/cli_common.hpp"
#include "common/commands.hpp"
#include "common/provenance.hpp"
#include "common/stop_signal.hpp"
#include "sfrida/core/error.hpp"

namespace sfrida::app {
namespace {

namespace fs = std::filesystem;


struct SweepCli {
  std::string grid, out, backend{"local"}, collect, status, run_task, sbatch{"sbatch"};
  long long jobs{1}, per_task{1}, max_running{4}, task{-1};
  std::vector<std::string> sbatch_args;
  bool wait{false}, quiet{false}, json{false};
};

[[noreturn]] void bad(const std::string& option, const std::string& reason) {
  throw InputError("sfrida sweep", option, reason);
}

/// The grid's folder: planned from --grid, or the one --out already holds.
SweepFolder folder_for(const SweepCli& c) {
  if (!c.grid.empty()) return plan_sweep(read_sweep_grid(c.grid), c.out);
  if (!fs::exists(fs::path(c.out) / "jobs.json")) bad("--grid", "is required (" + c.out + " holds no sweep yet)");
  return open_sweep(c.out);
}

void print_tally(const SweepFolder& f, const SweepTally& t, bool quiet) {
  if (quiet) return;
  std::printf("%zu jobs: %zu done, %zu failed, %zu pending; %s/sweep.csv\n", f.jobs.size(), t.done, t.failed,
              t.pending, f.dir.c_str());
  if (t.best) {
    const auto& job = f.jobs[*t.best];
    const JobRecord r = read_job_record(f, job);
    std::printf("best: %s, held-out soft IoU after calibration %.3f (before %.3f)\n", describe_job(f, job).c_str(),
                r.scores.soft_iou_after, r.scores.soft_iou_before);
  }
}

/// Exit 1 unless every job is done.
void fail_unless_all_done(const SweepFolder& f, const SweepTally& t) {
  if (t.failed + t.pending > 0)
    throw RuntimeFailure(std::to_string(t.failed) + " of " + std::to_string(f.jobs.size()) + " sweep jobs failed and " +
                         std::to_string(t.pending) + " did not run (see sweep.csv and the jobs' log.txt)");
}

void report_job(const SweepJob& job, const JobRecord& r, bool started) {
  if (started) std::fprintf(stderr, "%s: started\n", job.name.c_str());
  else if (r.status == JobStatus::failed)
    std::fprintf(stderr, "%s: failed (exit %d): %s\n", job.name.c_str(), r.exit_code, r.error.c_str());
  else if (r.status == JobStatus::pending)
    std::fprintf(stderr, "%s: stopped by a signal (no marker: a rerun runs it again)\n", job.name.c_str());
  else std::fprintf(stderr, "%s: done (%.1f s)\n", job.name.c_str(), r.seconds);
}

void run_local(const SweepCli& c, const nlohmann::json& provenance, const CLI::App& cmd) {
  if (c.jobs < 1 || c.jobs > 64) bad("--jobs = " + std::to_string(c.jobs), "must be in [1, 64]");
  const SweepFolder f = folder_for(c);
  write_run_config(f.dir, cmd);
  LocalSweepOptions opt{static_cast<int>(c.jobs), self_executable()};
  bool before_first_run = true;
  const auto records = run_local_sweep(f, opt, [&](const SweepJob& job, const JobRecord& r, bool started) {
    if (c.quiet) return;
    if (started) before_first_run = false;
    if (!started && before_first_run && r.status == JobStatus::done)
      std::fprintf(stderr, "%s: skipped (done in an earlier run)\n", job.name.c_str());
    else report_job(job, r, started);
  });
  const SweepTally t = collect_sweep(f, records, provenance);
  print_tally(f, t, c.quiet);
  fail_unless_all_done(f, t);
}

SlurmOptions slurm_options(const SweepCli& c) {
  SlurmOptions o;
  o.per_task = static_cast<int>(std::clamp<long long>(c.per_task, -1, 1000000));
  o.max_running = static_cast<int>(std::clamp<long long>(c.max_running, -1, 1000000));
  o.sbatch_args = c.sbatch_args;
  o.sbatch = c.sbatch;
  o.exe = self_executable();
  check_slurm_options(o);
  return o;
}

void run_slurm(const SweepCli& c, const nlohmann::json& provenance, const CLI::App& cmd) {
  const SlurmOptions o = slurm_options(c);  // before anything is written
  const SweepFolder f = folder_for(c);
  write_run_config(f.dir, cmd);
  const auto sub = submit_sweep(f, o);
  if (!sub) {
    if (!c.quiet) std::printf("every job of %s is done; nothing submitted\n", f.dir.c_str());
    const SweepTally t = collect_sweep(f, read_job_records(f), provenance);
    print_tally(f, t, c.quiet);
    return;
  }
  if (!c.quiet)
    std::printf("submitted Slurm job %s: array %s, %zu tasks of up to %d jobs; %s\n", sub->job_id.c_str(),
                sub->array.c_str(), sub->tasks, sub->per_task, sub->script.c_str());
  if (!c.wait) {
    if (!c.quiet)
      std::printf("watch it: sfrida sweep --status %s; gather it: sfrida sweep --collect %s\n", f.dir.c_str(),
                  f.dir.c_str());
    return;
  }
  std::map<std::size_t, std::string> seen;
  wait_for_submission(*sub, 1.0, [&](const SlurmQuery& q) {
    for (const auto& t : q.tasks) {
      if (seen[t.task] == t.state) continue;
      seen[t.task] = t.state;
      if (!c.quiet) std::fprintf(stderr, "task %zu: %s\n", t.task, t.state.c_str());
    }
  });
  const SweepTally t = collect_sweep(f, read_job_records(f), provenance);
  print_tally(f, t, c.quiet);
  fail_unless_all_done(f, t);
}

void run_collect(const SweepCli& c, const nlohmann::json& provenance) {
  const SweepFolder f = open_sweep(c.collect);
  print_tally(f, collect_sweep(f, read_job_records(f), provenance), c.quiet);
}

void print_slurm_status(const SweepFolder& f, const SlurmSubmission& s) {
  const auto q = query_slurm_job(s.job_id);
  if (!q) {
    std::printf("Slurm job %s: no answer from sacct or squeue; the folder above is all there is\n", s.job_id.c_str());
    return;
  }
  if (q->tasks.empty()) {
    std::printf("Slurm job %s (%s): no longer known to Slurm (finished before MinJobAge)\n", s.job_id.c_str(),
                q->source.c_str());
    return;
  }
  std::map<std::string, int> counts;
  for (const auto& t : q->tasks) ++counts[t.state];
  std::string summary;
  for (const auto& [state, n] : counts) summary += (summary.empty() ? "" : ", ") + std::to_string(n) + " " + state;
  std::printf("Slurm job %s (%s): %zu tasks: %s\n", s.job_id.c_str(), q->source.c_str(), q->tasks.size(),
              summary.c_str());
  for (const auto& t : q->tasks) {
    if (t.state == "COMPLETED" || slurm_state_active(t.state)) continue;
    const std::string last = last_log_line(task_log(f, s.job_id, t.task));
    std::printf("  task %zu (%s_%zu): %s, exit %d%s: %s\n", t.task, s.job_id.c_str(), t.task, t.state.c_str(),
                t.exit_code, t.signal ? (", signal " + std::to_string(t.signal)).c_str() : "",
                last.empty() ? "(no log line)" : last.c_str());
  }
}

std::string list_seconds(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + format_fixed(x, 1);
  return s;
}

void print_timing(const SlurmSubmission& s, const SlurmTiming& t) {
  if (t.tasks == 0) return;
  std::printf("Slurm job %s timing: %zu tasks ran; submission -> first job start of the first tasks: %s s", s.job_id.c_str(),
              t.tasks, list_seconds(t.submit_to_start).c_str());
  if (!t.slot_to_start.empty())
    std::printf("; a freed slot -> the next task's start: %s s", list_seconds(t.slot_to_start).c_str());
  std::printf("; submission -> last job end: %.1f s\n", t.submit_to_last_end);
}

// --status --json: what run_status prints, as one JSON object.
nlohmann::json status_json(const SweepFolder& f, const std::vector<JobRecord>& records, const SweepTally& t) {
  auto failed = nlohmann::json::array();
  for (std::size_t k = 0; k < records.size(); ++k)
    if (records[k].status == JobStatus::failed)
      failed.push_back({{"job", f.jobs[k].name}, {"exit_code", records[k].exit_code},
                        {"slurm_job", records[k].slurm_job}, {"error", records[k].error}});
  nlohmann::json doc = {{"dir", f.dir.string()}, {"jobs", f.jobs.size()}, {"done", t.done},
                        {"failed", t.failed},    {"pending", t.pending},  {"failed_jobs", failed},
                        {"slurm", nullptr}};
  const auto subs = read_submissions(f);
  if (subs.empty()) return doc;
  const SlurmSubmission& last = subs.back();
  nlohmann::json slurm = {{"job_id", last.job_id}, {"source", nullptr}, {"tasks", nlohmann::json::array()}};
  if (const auto q = query_slurm_job(last.job_id)) {
    slurm["source"] = q->source;
    for (const auto& task : q->tasks)
      slurm["tasks"].push_back({{"task", task.task}, {"state", task.state}, {"exit_code", task.exit_code},
                                {"signal", task.signal}});
  }
  auto timings = nlohmann::json::array();
  for (const auto& s : subs) {
    const SlurmTiming timing = slurm_timing(records, s);
    if (timing.tasks == 0) continue;
    timings.push_back({{"job_id", s.job_id}, {"tasks", timing.tasks}, {"submit_to_start_s", timing.submit_to_start},
                       {"slot_to_start_s", timing.slot_to_start}, {"submit_to_last_end_s", timing.submit_to_last_end}});
  }
  slurm["timing"] = timings;
  doc["slurm"] = slurm;
  return doc;
}

void run_status(const SweepCli& c) {
  const SweepFolder f = open_sweep(c.status);
  const auto records = read_job_records(f);
  const SweepTally t = tally_sweep(records);
  if (c.json) return print_json(status_json(f, records, t));
  std::printf("%s: %zu jobs: %zu done, %zu failed, %zu pending\n", f.dir.c_str(), f.jobs.size(), t.done, t.failed,
              t.pending);
  for (std::size_t k = 0; k < records.size(); ++k)
    if (records[k].status == JobStatus::failed)
      std::printf("  %s failed (exit %d)%s: %s\n", f.jobs[k].name.c_str(), records[k].exit_code,
                  records[k].slurm_job.empty() ? "" : (" in Slurm task " + records[k].slurm_job).c_str(),
                  records[k].error.c_str());
  const auto subs = read_submissions(f);
  if (subs.empty()) return;
  print_slurm_status(f, subs.back());
  for (const auto& s : subs) print_timing(s, slurm_timing(records, s));
}

void run_task(const SweepCli& c) {
  if (c.task < 0) bad("--task", "is required with --run-task (the array task id)");
  const SweepFolder f = open_sweep(c.run_task);
  std::string slurm_job;
  if (const char* id = std::getenv("SLURM_ARRAY_JOB_ID"))
    slurm_job = std::string(id) + "_" + (std::getenv("SLURM_ARRAY_TASK_ID") ? std::getenv("SLURM_ARRAY_TASK_ID") : "");
  const auto per_task = static_cast<int>(std::clamp<long long>(c.per_task, -1, 1000000));
  const auto done = run_sweep_task(f, static_cast<std::size_t>(c.task), per_task, self_executable(), slurm_job);
  std::string failures;
  for (const auto& [job, r] : done) {
    std::printf("%s: %s (%.1f s)\n", job.name.c_str(), std::string(to_word(r.status)).c_str(), r.seconds);
    if (r.status == JobStatus::failed)
      failures += (failures.empty() ? "" : "; ") + job.name + " failed (exit " + std::to_string(r.exit_code) + "): " +
                  r.error;
  }
  std::fflush(stdout);
  if (!failures.empty()) throw RuntimeFailure(failures);
}

void run_sweep_command(const SweepCli& c, const CLI::App& cmd) {
  install_stop_handlers();  // the job loops stop cleanly (docs/reliability.md#signals)
  const int modes = !c.out.empty() + !c.collect.empty() + !c.status.empty() + !c.run_task.empty();
  if (modes != 1) bad("--out/--collect/--status/--run-task", "give exactly one of them");
  if (c.json && c.status.empty()) bad("--json", "goes with --status only");
  if (!c.status.empty()) return run_status(c);
  if (!c.run_task.empty()) return run_task(c);
  // sweep.json records the command that collected it (docs/reliability.md#provenance).
  const nlohmann::json provenance = run_provenance(cmd);
  if (!c.collect.empty()) return run_collect(c, provenance);
  if (c.backend == "local") return run_local(c, provenance, cmd);
  if (c.backend == "slurm") return run_slurm(c, provenance, cmd);
  bad("--backend = " + c.backend, "must be local or slurm");
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto sw = std::make_shared<SweepCli>();
  auto* cmd = app.add_subcommand(
      "sweep",
      "Calibration over a grid of brush specs (sfrida.sweep file), one `sfrida calibrate` process per grid point.\n"
      "The folder DIR is the single source of truth: DIR/jobs.json (the job table), DIR/job_NNN/ (brush.json,\n"
      "log.txt, calibrate/, done.json or failed.json). Only jobs without done.json run; failed jobs do not stop\n"
      "the others. --backend local runs them here (--jobs at once); --backend slurm submits a Slurm job array.\n"
      "Writes DIR/sweep.csv, sweep.json (with the best point) and sweep_iou.png. Exit 1 when a job failed.\n"
      "  sfrida sweep --grid G --out DIR [--backend local --jobs N]\n"
      "  sfrida sweep --grid G --out DIR --backend slurm [--per-task M --max-running K --sbatch-arg=--partition=P\n"
      "               --wait]    (rerun it to resubmit the jobs without done.json)\n"
      "  sfrida sweep --status DIR | --collect DIR | --run-task DIR --task I [--per-task M]");
  cmd->add_option("--grid", sw->grid, "sweep grid file (may be left out when DIR already holds the sweep)");
  cmd->add_option("--out", sw->out, "sweep folder to run");
  cmd->add_option("--backend", sw->backend, "local or slurm")->capture_default_str();
  cmd->add_option("--jobs", sw->jobs, "local: jobs run at once")->capture_default_str();
  cmd->add_option("--per-task", sw->per_task, "slurm, --run-task: grid points per array task")->capture_default_str();
  cmd->add_option("--max-running", sw->max_running, "slurm: array tasks running at once (--array=...%K)")
      ->capture_default_str();
  cmd->add_option("--sbatch-arg", sw->sbatch_args,
                  "slurm: an sbatch option for the script, repeatable (--sbatch-arg=--partition=P, "
                  "--sbatch-arg=--account=A, --sbatch-arg=--time=1:00:00, --sbatch-arg=--mem=4G, "
                  "--sbatch-arg=--cpus-per-task=1)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--sbatch", sw->sbatch, "slurm: the sbatch program")->capture_default_str();
  cmd->add_flag("--wait", sw->wait, "slurm: wait for the array to finish, then collect");
  cmd->add_option("--collect", sw->collect, "gather what DIR holds into sweep.csv, sweep.json, sweep_iou.png");
  cmd->add_option("--status", sw->status, "what DIR's jobs and its last Slurm submission are doing");
  cmd->add_option("--run-task", sw->run_task, "run the jobs of one array task of DIR (what a Slurm task runs)");
  cmd->add_option("--task", sw->task, "with --run-task: the task id ($SLURM_ARRAY_TASK_ID)");
  add_quiet_flag(cmd, sw->quiet);
  add_json_flag(cmd, sw->json)->description("with --status: print it as one JSON document on stdout (nothing else on stdout)");
  cmd->callback([sw, cmd] { run_sweep_command(*sw, *cmd); });
}

}  // namespace sfrida::app
