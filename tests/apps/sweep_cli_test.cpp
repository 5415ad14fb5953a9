// `sfrida sweep` on the local backend and its bad inputs, through the real
// program: parallel jobs, a failed job, a killed sweep and its rerun, the
// sweep folder (job table, markers), collect and the best point. The Slurm
// backend against a real cluster is in sweep_slurm_test.cpp.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"
#include "apps/run_folder_util.hpp"
#include "apps/sweep_test_util.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/core/json_io.hpp"

extern char** environ;

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(SweepCli, TwoByTwoWithTwoJobsAndAFailedJob) {
  const fs::path dir = fresh_dir("sweep_2x2");
  const fs::path grid = write_grid(dir, write_truth(dir), true);
  const CliResult r = run_sfrida({"sweep", "--grid", grid.string(), "--out", (dir / "out").string(), "--jobs", "2"});
  EXPECT_EQ(r.status, 1) << r.err;  // two jobs failed, the others ran
  const auto rows = lines_of(slurp(dir / "out" / "sweep.csv"));
  ASSERT_EQ(rows.size(), 5u);  // header + one row per job
  EXPECT_EQ(rows[0].rfind("job,bristle_stiffness,bristle_count,status,exit_code,seconds,slurm_job,", 0), 0u) << rows[0];
  int done = 0, failed = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].find(",-3,failed,2,") != std::string::npos) ++failed;
    if (rows[i].find(",done,0,") != std::string::npos) ++done;
  }
  EXPECT_EQ(done, 2);
  EXPECT_EQ(failed, 2);
  EXPECT_NE(rows[2].find("bristle_count"), std::string::npos) << rows[2];  // the last line of the job's log
  EXPECT_TRUE(fs::exists(dir / "out" / "jobs.json"));
  EXPECT_TRUE(fs::exists(dir / "out" / "job_000" / "done.json"));
  EXPECT_FALSE(fs::exists(dir / "out" / "job_001" / "done.json"));
  EXPECT_TRUE(fs::exists(dir / "out" / "job_001" / "failed.json"));
  // The heat map: two axes.
  const Image plot = read_image(dir / "out" / "sweep_iou.png");
  EXPECT_EQ(plot.width, 720);
  EXPECT_EQ(plot.height, 520);
}

TEST(SweepCli, JobTableHoldsEveryPointAndTheBestIsNamed) {
  const fs::path dir = fresh_dir("sweep_table");
  const fs::path grid = write_grid(dir, write_truth(dir), false);
  const fs::path out = dir / "out";
  const CliResult r = run_sfrida({"sweep", "--grid", grid.string(), "--out", out.string(), "--jobs", "2", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto table = parse_json_file(out / "jobs.json");
  EXPECT_EQ(table.at("format"), "sfrida.sweep_jobs");
  ASSERT_EQ(table.at("jobs").size(), 4u);
  const auto& j3 = table.at("jobs").at(3);
  EXPECT_EQ(j3.at("job"), "job_003");
  EXPECT_EQ(j3.at("brush").at("bristle_stiffness").get<double>(), 0.012);
  EXPECT_EQ(j3.at("brush").at("bristle_count").get<int>(), 24);
  EXPECT_EQ(j3.at("args").at(0), "calibrate");
  EXPECT_EQ(parse_json_file(out / "job_003" / "brush.json"), j3.at("brush"));

  // The best point: the highest held-out soft IoU after calibration in sweep.csv.
  const auto cells = csv_cells(slurp(out / "sweep.csv"));
  ASSERT_EQ(cells.size(), 5u);
  const std::size_t c = column(cells[0], "heldout_soft_iou_after");
  std::size_t best = 1;
  for (std::size_t i = 2; i < cells.size(); ++i)
    if (std::stod(cells[i][c]) > std::stod(cells[best][c])) best = i;
  const auto result = parse_json_file(out / "sweep.json");
  EXPECT_EQ(result.at("best").at("job"), cells[best][0]);
  EXPECT_EQ(result.at("counts").at("done"), 4);
  EXPECT_EQ(result.at("provenance").at("command"), "sweep");  // docs/reliability.md#provenance
  EXPECT_NE(slurp(out / "config.toml").find("[sweep]\n"), std::string::npos);
  EXPECT_EQ(parse_json_file(out / "job_000" / "calibrate" / "report.json").at("provenance").at("command"), "calibrate");

  // --collect rewrites the same table from the folder; stdout names the best point.
  const std::string before = slurp(out / "sweep.csv");
  const CliResult col = run_sfrida({"sweep", "--collect", out.string()});
  ASSERT_EQ(col.status, 0) << col.err;
  EXPECT_EQ(slurp(out / "sweep.csv"), before);
  EXPECT_NE(col.out.find("best: " + cells[best][0] + " (bristle_stiffness = "), std::string::npos) << col.out;
  const CliResult st = run_sfrida({"sweep", "--status", out.string()});
  ASSERT_EQ(st.status, 0) << st.err;
  EXPECT_NE(st.out.find("4 jobs: 4 done, 0 failed, 0 pending"), std::string::npos) << st.out;
  // --status --json: the same figures as one JSON document, nothing else on stdout.
  const CliResult js = run_sfrida({"sweep", "--status", out.string(), "--json"});
  ASSERT_EQ(js.status, 0) << js.err;
  nlohmann::json status;
  ASSERT_NO_THROW(status = nlohmann::json::parse(js.out)) << js.out;
  EXPECT_EQ(status.at("jobs"), 4);
  EXPECT_EQ(status.at("done"), 4);
  EXPECT_EQ(status.at("failed"), 0);
  EXPECT_EQ(status.at("pending"), 0);
  EXPECT_TRUE(status.at("failed_jobs").empty());
  EXPECT_TRUE(status.at("slurm").is_null());  // never submitted to Slurm
  const CliResult bad = run_sfrida({"sweep", "--collect", out.string(), "--json"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--json"), std::string::npos) << bad.err;
}

TEST(SweepCli, KilledSweepRerunSkipsFinishedJobs) {
  const fs::path dir = fresh_dir("sweep_kill");
  const fs::path grid = write_grid(dir, write_truth(dir), false);
  const fs::path out = dir / "out";
  // Start the sweep in its own process group, kill the group once a job is done.
  std::vector<std::string> args{SFRIDA_EXE, "sweep", "--grid", grid.string(), "--out", out.string(), "--jobs", "1",
                                "--quiet"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, argv[0], nullptr, &attr, argv.data(), environ), 0);
  posix_spawnattr_destroy(&attr);
  bool killed = false;
  for (int i = 0; i < 6000; ++i) {
    if (fs::exists(out / "job_000" / "done.json")) {
      ::kill(-pid, SIGKILL);
      killed = true;
      break;
    }
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(killed) << "the sweep ended before it could be killed";
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
  const std::string marker = slurp(out / "job_000" / "done.json");
  const auto mtime = fs::last_write_time(out / "job_000" / "done.json");

  // The rerun needs no --grid: the folder holds it.
  const CliResult r = run_sfrida({"sweep", "--out", out.string(), "--jobs", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("job_000: skipped"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("job_000: started"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("job_001: started"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(out / "job_000" / "done.json"), marker);
  EXPECT_EQ(fs::last_write_time(out / "job_000" / "done.json"), mtime);
  const auto rows = lines_of(slurp(out / "sweep.csv"));
  ASSERT_EQ(rows.size(), 5u);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_NE(rows[i].find(",done,0,"), std::string::npos) << rows[i];
}

// docs/reliability.md#kill-and-resume: a sweep SIGKILLed (the sweep alone:
// its jobs die with it) at seeded moments, or stopped by SIGTERM, then run
// again, ends with the uninterrupted sweep's table; no job that had finished
// is run again, and no temporary is left.
class SweepRerun : public ::testing::Test {
 protected:
  static std::vector<std::string> args(const fs::path& out) {
    return {"sweep", "--grid", grid_->string(), "--out", out.string(), "--jobs", "2", "--quiet"};
  }
  static void SetUpTestSuite() {
    const fs::path dir = fresh_dir("sweep_rerun");
    grid_ = new fs::path(write_grid(dir, write_truth(dir), false));
    reference_ = new fs::path(dir / "ref");
    const auto start = std::chrono::steady_clock::now();
    const auto r = run_sfrida(args(*reference_));
    wall_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete grid_;
    delete reference_;
  }
  // sweep.csv without its wall times.
  static std::vector<std::vector<std::string>> table(const fs::path& out) {
    auto cells = csv_cells(slurp(out / "sweep.csv"));
    if (cells.empty()) return cells;
    const std::size_t seconds = column(cells[0], "seconds");
    for (std::size_t i = 1; i < cells.size(); ++i) cells[i][seconds] = "";
    return cells;
  }
  // Processes whose command line names `out` (jobs left behind by a killed sweep).
  static int processes_naming(const fs::path& out) {
    int n = 0;
    for (const auto& e : fs::directory_iterator("/proc")) {
      const std::string cmdline = slurp(e.path() / "cmdline");
      if (cmdline.find(out.string()) != std::string::npos) ++n;
    }
    return n;
  }
  // Reruns the sweep in `out` (the folder holds the grid) and checks what it ran.
  static void expect_finished_like_the_reference(const fs::path& out, const std::string& what) {
    std::map<std::string, std::string> markers;  // job -> done.json before the rerun
    for (int k = 0; k < 4; ++k) {
      const std::string job = "job_00" + std::to_string(k);
      if (fs::exists(out / job / "done.json")) markers[job] = slurp(out / job / "done.json");
    }
    const auto r = run_sfrida({"sweep", "--out", out.string(), "--jobs", "2"});
    ASSERT_EQ(r.status, 0) << what << ": " << r.err;
    std::printf("%s: %zu of 4 jobs had finished\n", what.c_str(), markers.size());
    for (const auto& [job, marker] : markers) {
      EXPECT_NE(r.err.find(job + ": skipped"), std::string::npos) << what << ": " << r.err;
      EXPECT_EQ(r.err.find(job + ": started"), std::string::npos) << what << ": " << job << " ran twice";
      EXPECT_EQ(slurp(out / job / "done.json"), marker) << what << ": " << job;
    }
    EXPECT_EQ(table(out), table(*reference_)) << what;
    for (int k = 0; k < 4; ++k) {
      const std::string job = "job_00" + std::to_string(k);
      const fs::path run = fs::path(job) / "calibrate";  // the job's calibrate run folder
      for (const char* f : {"plan.json", "width_vs_depth.png", "heldout_error.png"})
        EXPECT_TRUE(slurp(out / run / f) == slurp(*reference_ / run / f)) << what << ": " << run << "/" << f;
      // report.json but its provenance, which names the job's folder.
      ASSERT_TRUE(fs::exists(out / run / "report.json")) << what << ": " << run;
      auto report = nlohmann::json::parse(slurp(out / run / "report.json"));
      auto expected = nlohmann::json::parse(slurp(*reference_ / run / "report.json"));
      report.erase("provenance");
      expected.erase("provenance");
      EXPECT_EQ(report, expected) << what << ": " << run << "/report.json";
    }
    EXPECT_TRUE(temporaries_in(out).empty()) << what << ": " << temporaries_in(out).front();
  }
  static fs::path* grid_;
  static fs::path* reference_;
  static double wall_;
};
fs::path* SweepRerun::grid_ = nullptr;
fs::path* SweepRerun::reference_ = nullptr;
double SweepRerun::wall_ = 0.0;

TEST_F(SweepRerun, SigkillAtSeededMomentsThenTheRerunFinishesEachJobOnce) {
  int kill = 0;
  for (double at : seeded_moments(14, 2, wall_)) {
    const fs::path out = fresh_dir("sweep_sigkill_" + std::to_string(kill++)) / "out";
    const auto r = run_sfrida_signalled_during(args(out), at, SIGKILL, out);
    ASSERT_TRUE(r.signal_sent) << "the sweep ended before the SIGKILL at " << at << " s";
    // Its running jobs die with it (PR_SET_PDEATHSIG): none is left to write into the folder.
    for (int i = 0; i < 100 && processes_naming(out) > 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_EQ(processes_naming(out), 0) << "a job outlived the SIGKILLed sweep";
    // sweep.csv is written once every job has ended: a kill may land while
    // the sweep collects (the machine's load differs from the reference run's).
    int done = 0;
    for (int k = 0; k < 4; ++k) done += fs::exists(out / ("job_00" + std::to_string(k)) / "done.json") ? 1 : 0;
    EXPECT_TRUE(!fs::exists(out / "sweep.csv") || done == 4) << "sweep.csv with " << done << " of 4 jobs done";
    expect_finished_like_the_reference(out, "SIGKILL at " + std::to_string(at) + " s");
  }
}

TEST_F(SweepRerun, SigtermStopsTheRunningJobsWithoutMarkers) {
  const fs::path out = fresh_dir("sweep_sigterm") / "out";
  // Once the first job is done: others are running.
  const auto r = run_sfrida_and_signal(args(out), [&] { return fs::exists(out / "job_000" / "done.json"); }, SIGTERM);
  ASSERT_TRUE(r.signal_sent) << "the sweep ended before the signal";
  EXPECT_EQ(r.status, 128 + SIGTERM) << r.err;
  EXPECT_NE(r.err.find("stopped by SIGTERM"), std::string::npos) << r.err;
  EXPECT_EQ(processes_naming(out), 0) << "the sweep left a job running";
  for (int k = 0; k < 4; ++k)  // a job the signal stopped has no marker: neither done nor failed
    EXPECT_FALSE(fs::exists(out / ("job_00" + std::to_string(k)) / "failed.json")) << k;
  expect_finished_like_the_reference(out, "SIGTERM");
}

/// Every file under `dir` with its bytes: to check that a refused command wrote nothing.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    files[e.path().string()] = e.is_regular_file() ? slurp(e.path()) : "<dir>";
  return files;
}

void expect_refused(const std::vector<std::string>& args, const std::string& needle, const fs::path& out) {
  const auto before = snapshot(out);
  const CliResult r = run_sfrida(args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  EXPECT_EQ(snapshot(out), before) << "the refused command changed " << out;
}

TEST(SweepCli, BadInputsExitWithTwoAndWriteNothing) {
  const fs::path dir = fresh_dir("sweep_bad");
  const fs::path truth = write_truth(dir);
  const std::string grid = write_grid(dir, truth, false).string();
  const fs::path fresh = dir / "never";
  expect_refused({"sweep", "--grid", grid, "--out", fresh.string(), "--backend", "cloud"}, "--backend = cloud",
                 fresh);
  EXPECT_FALSE(fs::exists(fresh));
  expect_refused({"sweep", "--grid", grid, "--out", fresh.string(), "--backend", "slurm", "--per-task", "0"},
                 "--per-task = 0", fresh);
  expect_refused({"sweep", "--grid", grid, "--out", fresh.string(), "--backend", "slurm", "--max-running", "0"},
                 "--max-running = 0", fresh);
  expect_refused({"sweep", "--grid", grid, "--out", fresh.string(), "--backend", "slurm", "--sbatch",
                  (dir / "no" / "sbatch").string()},
                 "no such program", fresh);
  expect_refused({"sweep", "--grid", grid, "--out", fresh.string(), "--backend", "slurm", "--sbatch-arg=--array=0-9"},
                 "is set by the sweep itself", fresh);
  expect_refused({"sweep", "--grid", grid, "--out", fresh.string(), "--backend", "slurm", "--sbatch-arg=partition"},
                 "must be one sbatch option", fresh);
  expect_refused({"sweep", "--out", fresh.string(), "--collect", fresh.string()}, "give exactly one", fresh);
  expect_refused({"sweep", "--status", fresh.string()}, "not a sweep folder", fresh);
  EXPECT_FALSE(fs::exists(fresh));

  // A folder planned from one grid refuses another (a one-point grid, one job).
  nlohmann::json small = parse_json_file(grid);
  small["axes"] = nlohmann::json::array({{{"field", "bristle_stiffness"}, {"values", {0.008}}}});
  write_text(dir / "small.json", small.dump());
  const fs::path out = dir / "out";
  const CliResult ok = run_sfrida({"sweep", "--grid", (dir / "small.json").string(), "--out", out.string(), "--quiet"});
  ASSERT_EQ(ok.status, 0) << ok.err;
  expect_refused({"sweep", "--grid", grid, "--out", out.string()}, "made from another grid", out);
  expect_refused({"sweep", "--run-task", out.string(), "--task", "1"}, "--task = 1", out);
  expect_refused({"sweep", "--run-task", out.string()}, "--task", out);
  // A non-empty folder that is not a sweep.
  fs::create_directories(dir / "other");
  write_text(dir / "other" / "x.txt", "x");
  expect_refused({"sweep", "--grid", grid, "--out", (dir / "other").string()}, "holds no sweep job table",
                 dir / "other");
  // Grid values of the wrong type.
  nlohmann::json typed = parse_json_file(grid);
  typed["axes"][0]["values"] = {0.004, "stiff"};
  write_text(dir / "typed.json", typed.dump());
  expect_refused({"sweep", "--grid", (dir / "typed.json").string(), "--out", fresh.string()}, "must all be numbers",
                 fresh);
}

TEST(SweepCli, TenThousandPointsOnThreeAxesStayOneJobTable) {
  const fs::path dir = fresh_dir("sweep_big");
  nlohmann::json g = parse_json_file(write_grid(dir, write_truth(dir), false));
  auto values = [](int n, double lo, double step) {
    nlohmann::json v = nlohmann::json::array();
    for (int i = 0; i < n; ++i) v.push_back(lo + step * i);
    return v;
  };
  g["axes"] = nlohmann::json::array({{{"field", "bristle_stiffness"}, {"values", values(10, 0.004, 0.001)}},
                                     {{"field", "tuft_length"}, {"values", values(10, 0.018, 0.0005)}},
                                     {{"field", "bristle_damping"}, {"values", values(100, 1e-5, 1e-7)}}});
  write_text(dir / "big.json", g.dump());
  // The table is planned and the array script written; /bin/true as sbatch
  // prints no job id, which is a failure of the run (exit 1), not bad input.
  const fs::path out = dir / "out";
  const CliResult r = run_sfrida({"sweep", "--grid", (dir / "big.json").string(), "--out", out.string(), "--backend",
                                  "slurm", "--per-task", "100", "--sbatch", "/bin/true"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("printed no job id"), std::string::npos) << r.err;
  const auto table = parse_json_file(out / "jobs.json");
  ASSERT_EQ(table.at("jobs").size(), 10000u);
  EXPECT_EQ(table.at("jobs").at(0).at("job"), "job_0000");
  EXPECT_EQ(table.at("jobs").at(9999).at("job"), "job_9999");
  // The last axis varies fastest.
  EXPECT_DOUBLE_EQ(table.at("jobs").at(101).at("brush").at("bristle_damping").get<double>(), 1e-5 + 1e-7);
  EXPECT_DOUBLE_EQ(table.at("jobs").at(101).at("brush").at("tuft_length").get<double>(), 0.018 + 0.0005);
  EXPECT_NE(slurp(out / "slurm" / "submit_0.sbatch").find("#SBATCH --array=0-99%4\n"), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "slurm" / "submissions.json"));  // nothing was submitted

  // One point more is refused.
  g["axes"][2]["values"].push_back(2e-5);
  write_text(dir / "bigger.json", g.dump());
  expect_refused({"sweep", "--grid", (dir / "bigger.json").string(), "--out", (dir / "o2").string()},
                 "more than 10000 points", dir / "o2");
}

}  // namespace
}  // namespace sfrida::test
