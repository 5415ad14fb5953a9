// `sfrida sweep --backend slurm` against a real single-node Slurm cluster
// (munged, slurmctld, slurmd) that ctest starts before this suite and stops
// after it (tests/CMakeLists.txt: fixture slurm_cluster, scripts/slurm_local.sh).
// No mock: when the cluster is not up, every test here fails with the reason.
#include <chrono>
#include <cstdlib>
#include <map>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"
#include "apps/sweep_test_util.hpp"
#include "sfrida/core/json_io.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

class SweepSlurm : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* conf = std::getenv("SLURM_CONF");
    ASSERT_NE(conf, nullptr) << "SLURM_CONF is not set: run this suite through ctest, whose fixture "
                                "slurm_cluster starts the cluster (scripts/slurm_local.sh start)";
    const ProgramResult info = run_program({"sinfo", "--noheader", "--format=%T"});
    ASSERT_EQ(info.status, 0) << "the Slurm cluster of " << conf << " does not answer: " << info.output;
    ASSERT_TRUE(info.output.find("idle") != std::string::npos || info.output.find("mixed") != std::string::npos ||
                info.output.find("allocated") != std::string::npos)
        << "the node is not up: " << info.output;
  }
};

/// sweep.csv without the columns that differ between backends and runs.
std::vector<std::vector<std::string>> comparable(const fs::path& csv) {
  auto rows = csv_cells(slurp(csv));
  std::vector<std::size_t> drop;
  for (std::size_t i = 0; i < rows.at(0).size(); ++i)
    if (rows[0][i] == "seconds" || rows[0][i] == "slurm_job") drop.push_back(i);
  for (auto& r : rows)
    for (auto it = drop.rbegin(); it != drop.rend(); ++it) r.erase(r.begin() + static_cast<long>(*it));
  return rows;
}

std::string job_id_of(const std::string& submit_output) {
  const std::string key = "submitted Slurm job ";
  const auto p = submit_output.find(key);
  if (p == std::string::npos) return "";
  return submit_output.substr(p + key.size(), submit_output.find(':', p) - p - key.size());
}

/// Waits until no task of the job is pending or running (squeue keeps finished ones for MinJobAge).
bool wait_idle(const std::string& job_id, int max_seconds) {
  for (int i = 0; i < max_seconds * 4; ++i) {
    const ProgramResult q = run_program({"squeue", "--jobs=" + job_id, "--noheader", "--states=PD,R,CG,CF", "--format=%i"});
    if (q.status == 0 && lines_of(q.output).empty()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  return false;
}

TEST_F(SweepSlurm, EndToEndMatchesTheLocalBackend) {
  const fs::path dir = fresh_dir("slurm_e2e");
  const fs::path grid = write_grid(dir, write_truth(dir), false);
  const CliResult local = run_sfrida({"sweep", "--grid", grid.string(), "--out", (dir / "local").string(), "--jobs", "2"});
  ASSERT_EQ(local.status, 0) << local.err;
  const CliResult slurm = run_sfrida({"sweep", "--grid", grid.string(), "--out", (dir / "slurm").string(), "--backend",
                                      "slurm", "--per-task", "2", "--max-running", "2", "--wait"});
  ASSERT_EQ(slurm.status, 0) << slurm.out << slurm.err;
  const std::string id = job_id_of(slurm.out);
  ASSERT_FALSE(id.empty()) << slurm.out;
  EXPECT_NE(slurm.out.find("array 0-1%2, 2 tasks of up to 2 jobs"), std::string::npos) << slurm.out;
  const std::string script = slurp(dir / "slurm" / "slurm" / "submit_0.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-1%2\n"), std::string::npos) << script;
  EXPECT_NE(script.find("--run-task"), std::string::npos) << script;

  // The same rows, apart from times and job ids.
  const auto a = comparable(dir / "local" / "sweep.csv"), b = comparable(dir / "slurm" / "sweep.csv");
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(a, b);
  // Each job ran in the array task of its slice (two jobs per task).
  const auto cells = csv_cells(slurp(dir / "slurm" / "sweep.csv"));
  std::size_t sj = 0;
  for (std::size_t i = 0; i < cells[0].size(); ++i)
    if (cells[0][i] == "slurm_job") sj = i;
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(cells[k + 1][sj], id + "_" + std::to_string(k / 2));
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_TRUE(fs::exists(dir / "slurm" / "slurm" / ("task_" + id + "_" + std::to_string(k / 2) + ".log")));
  // The best point is the same.
  EXPECT_EQ(parse_json_file(dir / "local" / "sweep.json").at("best"),
            parse_json_file(dir / "slurm" / "sweep.json").at("best"));

  // Resubmitting a finished sweep submits nothing.
  const CliResult again = run_sfrida({"sweep", "--out", (dir / "slurm").string(), "--backend", "slurm"});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find("nothing submitted"), std::string::npos) << again.out;
  EXPECT_FALSE(fs::exists(dir / "slurm" / "slurm" / "submit_1.sbatch"));
}

TEST_F(SweepSlurm, FailedTaskIsReportedAndTheOthersComplete) {
  const fs::path dir = fresh_dir("slurm_fail");
  const fs::path grid = write_grid(dir, write_truth(dir), true);  // jobs 1 and 3: bristle_count -3
  const fs::path out = dir / "out";
  const CliResult r = run_sfrida({"sweep", "--grid", grid.string(), "--out", out.string(), "--backend", "slurm",
                                  "--max-running", "2", "--wait"});
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  const std::string id = job_id_of(r.out);
  ASSERT_FALSE(id.empty()) << r.out;
  EXPECT_TRUE(fs::exists(out / "job_000" / "done.json"));
  EXPECT_TRUE(fs::exists(out / "job_002" / "done.json"));
  EXPECT_FALSE(fs::exists(out / "job_001" / "done.json"));
  EXPECT_FALSE(fs::exists(out / "job_003" / "done.json"));
  const auto rows = lines_of(slurp(out / "sweep.csv"));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_NE(rows[2].find(",-3,failed,2,"), std::string::npos) << rows[2];

  const CliResult st = run_sfrida({"sweep", "--status", out.string()});
  ASSERT_EQ(st.status, 0) << st.err;
  EXPECT_NE(st.out.find("4 jobs: 2 done, 2 failed, 0 pending"), std::string::npos) << st.out;
  EXPECT_NE(st.out.find("job_001 failed (exit 2) in Slurm task " + id + "_1: "), std::string::npos) << st.out;
  EXPECT_NE(st.out.find("bristle_count"), std::string::npos) << st.out;
  // The task as Slurm saw it: its state, its exit code, the last line of its log.
  EXPECT_NE(st.out.find("task 1 (" + id + "_1): FAILED, exit 1: sfrida: failure: job_001 failed (exit 2)"),
            std::string::npos)
      << st.out;
  EXPECT_NE(st.out.find("task 3 (" + id + "_3): FAILED, exit 1: "), std::string::npos) << st.out;
  EXPECT_EQ(st.out.find("task 0 ("), std::string::npos) << st.out;
}

TEST_F(SweepSlurm, ResubmitAfterACancelledTaskRunsOnlyItsJobs) {
  const fs::path dir = fresh_dir("slurm_cancel");
  // Longer jobs, so that task 1 is still running when scancel reaches it on
  // a loaded machine: the 48 strokes painted on the twin (10-30 s a job). The
  // model painter's jobs converge in about 2 s whatever their iterations, and
  // were over before scancel on a loaded machine.
  const fs::path grid = write_grid(dir, write_truth(dir), false, "4x3x4");
  nlohmann::json g = parse_json_file(grid);
  g["calibrate_args"] = {"--painter", "twin", "--grid-size", "4x3x4", "--width", "256", "--iters", "8"};
  write_text(grid, g.dump(2));
  const fs::path out = dir / "out";
  const CliResult sub = run_sfrida({"sweep", "--grid", grid.string(), "--out", out.string(), "--backend", "slurm",
                                    "--max-running", "2"});
  ASSERT_EQ(sub.status, 0) << sub.out << sub.err;
  const std::string id = job_id_of(sub.out);
  ASSERT_FALSE(id.empty()) << sub.out;

  // A resubmission while the array runs is refused.
  const CliResult busy = run_sfrida({"sweep", "--out", out.string(), "--backend", "slurm"});
  EXPECT_EQ(busy.status, 2) << busy.out << busy.err;
  EXPECT_NE(busy.err.find("still has tasks"), std::string::npos) << busy.err;

  // Cancel task 1 once its job has started.
  bool started = false;
  for (int i = 0; i < 1200 && !started; ++i) {
    started = fs::exists(out / "job_001" / "log.txt");
    if (!started) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(started) << "job_001 never started";
  const ProgramResult cancel = run_program({"scancel", id + "_1"});
  ASSERT_EQ(cancel.status, 0) << cancel.output;
  ASSERT_TRUE(wait_idle(id, 120)) << "the array did not finish";
  ASSERT_FALSE(fs::exists(out / "job_001" / "done.json")) << "job_001 finished before scancel reached it";
  for (const char* j : {"job_000", "job_002", "job_003"}) ASSERT_TRUE(fs::exists(out / j / "done.json")) << j;
  const CliResult st = run_sfrida({"sweep", "--status", out.string()});
  EXPECT_NE(st.out.find("3 done, 0 failed, 1 pending"), std::string::npos) << st.out;
  EXPECT_NE(st.out.find("task 1 (" + id + "_1): CANCELLED"), std::string::npos) << st.out;
  std::map<std::string, std::string> markers;
  for (const char* j : {"job_000", "job_002", "job_003"}) markers[j] = slurp(out / j / "done.json");

  // The resubmission runs task 1 only, and leaves the finished jobs alone.
  const CliResult re = run_sfrida({"sweep", "--out", out.string(), "--backend", "slurm", "--wait"});
  ASSERT_EQ(re.status, 0) << re.out << re.err;
  const std::string id2 = job_id_of(re.out);
  EXPECT_NE(id2, id);
  EXPECT_NE(re.out.find("array 1%4, 1 tasks"), std::string::npos) << re.out;
  for (const auto& [j, m] : markers) EXPECT_EQ(slurp(out / j / "done.json"), m) << j;
  EXPECT_EQ(parse_json_file(out / "job_001" / "done.json").at("slurm_job"), id2 + "_1");
  const auto subs = parse_json_file(out / "slurm" / "submissions.json").at("submissions");
  ASSERT_EQ(subs.size(), 2u);
  EXPECT_EQ(subs[0].at("job_id"), id);
  EXPECT_EQ(subs[1].at("array"), "1%4");
}

}  // namespace
}  // namespace sfrida::test
