// `sfrida paint` end to end on the real twin: plan + execute + comparison,
// FRIDA's batch loop with re-planning on the photographed canvas, bad input.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// Re-plans run FRIDA's default 150 iterations.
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
    EXPECT_GT(m[k]["ssim"].get<double>(), 0.0) << k;
    EXPECT_LE(m[k]["ssim"].get<double>(), 1.0) << k;
  }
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

TEST(PaintCli, BadInputExitsTwoAndWritesNothing) {
  const fs::path base = fresh_dir("paint_bad");
  const std::string target = source_path("assets/targets/sunset.png").string();
  const std::vector<std::vector<std::string>> cases = {
      {"--target", target, "--batches", "0"},
      {"--target", target, "--batches", "2", "--resume", base.string()},
      {"--target", target, "--replan-iters", "-1"},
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
