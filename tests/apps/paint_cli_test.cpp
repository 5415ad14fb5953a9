// `sfrida paint` end to end on the real twin: plan + execute + comparison,
// FRIDA's batch loop with re-planning on the photographed canvas, bad input.
#include <gtest/gtest.h>

#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"
#include "apps/run_folder_util.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// Re-plans run as many iterations as the plan (--iters 80).
std::vector<std::string> paint_args(const fs::path& out, const std::string& strokes, const std::string& batches) {
  return {"paint",     "--target",   source_path("assets/targets/shapes.png").string(),
          "--out",     out.string(), "--strokes", strokes, "--iters", "80", "--seed", "3",
          "--batches", batches,      "--no-video", "--quiet"};
}

TEST(PaintCli, PlansExecutesAndComparesInOneRunFolder) {
  const fs::path out = fresh_dir("paint_one") / "run";
  const auto r = run_sfrida(paint_args(out, "6", "1"));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"plan.json", "planned.png", "canvas.png", "painted.png", "scene.xml", "report.json", "log.txt"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto report = read_json(out / "report.json");
  EXPECT_EQ(report["command"], "paint");
  EXPECT_EQ(report["strokes"].size(), 6u);
  const auto& m = report["metrics"];
  for (const char* k : {"planned_vs_canvas", "canvas_vs_target"}) {
    ASSERT_TRUE(m.contains(k)) << k;
    std::printf("6 strokes, %s: SSIM %.3f, mean dE2000 %.2f\n", k, m[k]["ssim"].get<double>(),
                m[k]["mean_delta_e2000"].get<double>());
  }
  // Measured: planned vs canvas SSIM 0.957 (mean dE2000 0.79), canvas vs
  // target SSIM 0.725 (six strokes cover little of the target): bounded with margin.
  EXPECT_GT(m["planned_vs_canvas"]["ssim"].get<double>(), 0.9);
  EXPECT_LT(m["planned_vs_canvas"]["mean_delta_e2000"].get<double>(), 2.0);
  EXPECT_GT(m["canvas_vs_target"]["ssim"].get<double>(), 0.65);
  EXPECT_LE(m["planned_vs_canvas"]["ssim"].get<double>(), 1.0);
  // The planner's own report, each term at the start and the end.
  const auto& loss = report["plan_report"]["loss"];
  EXPECT_LT(loss["final"]["total"].get<double>(), loss["initial"]["total"].get<double>());
  EXPECT_TRUE(loss["final"]["terms"].contains("target_l2"));
}

// FRIDA's loop: paint a third, photograph, register, re-plan the rest on the
// photo; repeated. Against the same plan painted open-loop (--batches 1).
TEST(PaintCli, ReplanningInThreeBatchesIsAtLeastAsCloseToTheTargetAsOpenLoop) {
  const fs::path open_loop = fresh_dir("paint_b1") / "run";
  const fs::path batched = fresh_dir("paint_b3") / "run";
  auto r = run_sfrida(paint_args(open_loop, "30", "1"));
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_sfrida(paint_args(batched, "30", "3"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto a = read_json(open_loop / "report.json");
  const auto b = read_json(batched / "report.json");
  // The same initial plan.
  EXPECT_EQ(a["plan_report"]["loss"]["final"]["total"], b["plan_report"]["loss"]["final"]["total"]);
  ASSERT_EQ(b["batches"]["count"], 3);
  for (int k = 0; k < 2; ++k) {
    const auto& batch = b["batches"]["list"][k];
    EXPECT_GE(batch["markers_found"].get<int>(), 3) << "batch " << k;
    EXPECT_TRUE(fs::exists(batched / batch["registered_photo"].get<std::string>()));
  }
  // Painted strokes stay as planned; the re-planned ones moved.
  const auto planned = read_json(batched / "plan.json")["strokes"];
  const auto executed = read_json(batched / "executed_plan.json")["strokes"];
  ASSERT_EQ(planned.size(), executed.size());
  const std::size_t first_batch_end = b["batches"]["list"][0]["end_stroke"].get<std::size_t>();
  for (std::size_t i = 0; i < first_batch_end; ++i) EXPECT_EQ(planned[i], executed[i]) << "stroke " << i;
  std::size_t changed = 0;
  for (std::size_t i = first_batch_end; i < planned.size(); ++i) changed += planned[i] != executed[i] ? 1 : 0;
  EXPECT_GT(changed, 0u);
  const double ssim_open = a["metrics"]["canvas_vs_target"]["ssim"].get<double>();
  const double ssim_batched = b["metrics"]["canvas_vs_target"]["ssim"].get<double>();
  std::printf("painted vs target SSIM: open loop %.4f, 3 batches with re-planning %.4f\n", ssim_open, ssim_batched);
  RecordProperty("ssim_open_loop", std::to_string(ssim_open));
  RecordProperty("ssim_three_batches", std::to_string(ssim_batched));
  EXPECT_GE(ssim_batched, ssim_open);
  // The L1 distance, the measure nearest the re-plans' L2 term, falls too.
  EXPECT_LE(b["metrics"]["canvas_vs_target"]["l1"].get<double>(), a["metrics"]["canvas_vs_target"]["l1"].get<double>());
}

// docs/reliability.md#batched-runs: `paint --batches 3` stopped (--stop-after,
// SIGTERM, SIGKILL at seeded moments) and resumed paints what the
// uninterrupted run paints: every output byte for byte but the log (a
// resumed run appends to it), timings.json and the checkpoint.
class PaintBatches : public ::testing::Test {
 protected:
  static std::vector<std::string> args(const fs::path& out) {
    return {"paint",          "--target",     source_path("assets/targets/shapes.png").string(),
            "--out",          out.string(),   "--strokes", "5", "--iters", "20", "--seed", "3", "--batches", "3",
            "--replan-iters", "10",           "--no-video", "--quiet", "--checkpoint-every", "1"};
  }
  static void SetUpTestSuite() {
    reference_ = new fs::path(fresh_dir("batches_ref"));
    const auto r = run_sfrida(args(*reference_));
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() { delete reference_; }
  static const std::vector<std::string>& skipped() {
    // report.json and config.toml record how each run was started (another --out, --resume,
    // --stop-after: docs/reliability.md#provenance); report.json is compared without that below.
    static const std::vector<std::string> skip = {"timings.json", "checkpoint/", "log.txt", "report.json", "config.toml"};
    return skip;
  }
  static nlohmann::json report_without_provenance(const fs::path& dir) {
    auto j = nlohmann::json::parse(slurp(dir / "report.json"));
    j.erase("provenance");
    return j;
  }
  // Resumes `out` (or reruns it when no checkpoint was written yet) and compares with the reference.
  static void expect_resumed_like_the_reference(const fs::path& out, const std::string& what) {
    const bool resumable = fs::exists(out / "checkpoint" / "state.bin");
    std::printf("%s: %s\n", what.c_str(), resumable ? "resumed" : "rerun (no checkpoint yet)");
    const auto r = run_sfrida(resumable ? with(args(out), {"--resume", out.string()}) : args(out));
    ASSERT_EQ(r.status, 0) << what << ": " << r.err;
    const auto differ = output_differences(outputs_of(*reference_, skipped()), outputs_of(out, skipped()));
    EXPECT_TRUE(differ.empty()) << what << (resumable ? " (resumed)" : " (rerun)") << ": " << differ.front();
    EXPECT_EQ(report_without_provenance(*reference_), report_without_provenance(out)) << what << ": report.json";
    EXPECT_TRUE(temporaries_in(out).empty()) << what << ": " << temporaries_in(out).front();
  }
  static fs::path* reference_;
};
fs::path* PaintBatches::reference_ = nullptr;

TEST_F(PaintBatches, TheReferenceRunKeepsItsBatchesAndCheckpoint) {
  const auto report = nlohmann::json::parse(slurp(*reference_ / "report.json"));
  ASSERT_EQ(report["batches"]["count"], 3);
  for (const char* f : {"batch1_registered.png", "batch2_registered.png", "executed_plan.json", "checkpoint/state.bin"})
    EXPECT_TRUE(fs::exists(*reference_ / f)) << f;
  const std::string log = slurp(*reference_ / "log.txt");
  EXPECT_NE(log.find("checkpoint at the start of batch 2"), std::string::npos) << log;
  EXPECT_NE(log.find("checkpoint at the start of batch 3"), std::string::npos) << log;
}

TEST_F(PaintBatches, StopAfterInTheSecondBatchThenResumeIsByteIdentical) {
  const fs::path out = fresh_dir("batches_stop");
  // Strokes 0 | 1 2 | 3 4: the stop after stroke 1 falls inside batch 2.
  const auto r = run_sfrida(with(args(out), {"--stop-after", "2"}));
  ASSERT_EQ(r.status, 1) << r.err;
  EXPECT_FALSE(fs::exists(out / "canvas.png"));
  EXPECT_TRUE(fs::exists(out / "batch1_registered.png"));
  expect_resumed_like_the_reference(out, "--stop-after 2");
  EXPECT_NE(slurp(out / "log.txt").find("of batch 2"), std::string::npos) << slurp(out / "log.txt");
}

TEST_F(PaintBatches, SigtermStopsCleanlyAndResumes) {
  const fs::path out = fresh_dir("batches_sigterm");
  const fs::path log = out / "log.txt";
  // Once batch 1 is painted: the signal falls in its photo, the re-plan or batch 2.
  const auto r = run_sfrida_and_signal(
      args(out), [&] { return fs::exists(log) && slurp(log).find("batch 1 of 3 painted") != std::string::npos; },
      SIGTERM);
  ASSERT_TRUE(r.signal_sent) << "the run ended before the signal";
  EXPECT_EQ(r.status, 128 + SIGTERM) << r.err;
  EXPECT_NE(r.err.find("stopped by SIGTERM"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out / "checkpoint" / "state.bin"));
  EXPECT_TRUE(temporaries_in(out).empty()) << temporaries_in(out).front();
  EXPECT_FALSE(fs::exists(out / "canvas.png"));
  const std::string stopped = slurp(log).substr(slurp(log).find("stopped by SIGTERM"));
  std::printf("%s", stopped.substr(0, stopped.find('\n') + 1).c_str());
  expect_resumed_like_the_reference(out, "SIGTERM");
}

TEST_F(PaintBatches, SigkillAtSeededMomentsThenResumeIsByteIdentical) {
  // The whole run: reading and planning, then the twin.
  const auto timings = nlohmann::json::parse(slurp(*reference_ / "timings.json"));
  const double wall = timings.at("wall_time_s").get<double>() + timings.at("plan").at("read_inputs_s").get<double>() +
                      timings.at("plan").at("optimize_s").get<double>();
  int kill = 0;
  for (double at : seeded_moments(14, 2, wall)) {
    const fs::path out = fresh_dir("batches_sigkill_" + std::to_string(kill++));
    const auto r = run_sfrida_signalled_during(args(out), at, SIGKILL, out);
    ASSERT_TRUE(r.signal_sent) << "the run ended before the SIGKILL at " << at << " s";
    expect_resumed_like_the_reference(out, "SIGKILL at " + std::to_string(at) + " s");
  }
}

TEST(PaintCli, BadInputExitsTwoAndWritesNothing) {
  const fs::path base = fresh_dir("paint_bad");
  const std::string target = source_path("assets/targets/sunset.png").string();
  const std::vector<std::vector<std::string>> cases = {
      {"--target", target, "--batches", "0"},
      {"--target", target, "--batches", "2", "--resume", base.string()},
      {"--target", target, "--replan-iters", "-2"},
      {"--target", (base / "missing.png").string()},
      {"--target", target, "--brush", (base / "missing_brush.json").string()},
      {"--target", target, "--robot", "ur5"},
      {"--target", target, "--strokes", "0"},
      {"--audio", (base / "missing.wav").string()},
  };
  int k = 0;
  for (const auto& c : cases) {
    const fs::path out = base / ("run" + std::to_string(k++));
    std::vector<std::string> args{"paint", "--out", out.string(), "--quiet", "--iters", "5", "--strokes", "3"};
    args.insert(args.end(), c.begin(), c.end());
    const auto r = run_sfrida(args);
    EXPECT_EQ(r.status, 2) << c[c.size() - 2] << " " << c.back() << ": " << r.err;
    EXPECT_FALSE(r.err.empty());
    EXPECT_FALSE(fs::exists(out)) << "wrote " << out;
  }
}

}  // namespace
}  // namespace sfrida::test
