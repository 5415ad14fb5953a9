// `sfrida plan` end to end on a sample target: 100 strokes x 100 iterations
// halve the loss of the initial grid and raise SSIM; a second run is
// byte-identical; `sfrida render` of the plan reproduces planned.png.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CliResult plan_sunset(const fs::path& out) {
  return run_sfrida({"plan", "--target", source_path("assets/targets/sunset.png").string(), "--out", out.string(),
                     "--strokes", "100", "--iters", "100", "--seed", "7", "--quiet"});
}

TEST(PlanEndToEnd, HalvesTheLossRaisesSsimAndRepeatsByteForByte) {
  const auto dir = fresh_dir("plan_e2e");
  const auto r1 = plan_sunset(dir / "a");
  ASSERT_EQ(r1.status, 0) << r1.err;
  for (const char* f : {"plan.json", "planned.png", "report.json"}) ASSERT_TRUE(fs::exists(dir / "a" / f)) << f;

  const auto report = nlohmann::json::parse(bytes_of(dir / "a" / "report.json"));
  EXPECT_EQ(report.at("format"), "sfrida.report");
  EXPECT_EQ(report.at("version"), 1);
  EXPECT_EQ(report.at("seed"), 7);
  const auto& loss = report.at("loss");
  const double initial = loss.at("initial").at("total").get<double>();
  const double final_loss = loss.at("final").at("total").get<double>();
  EXPECT_EQ(loss.at("initial").at("iteration"), 0);
  EXPECT_EQ(loss.at("final").at("iteration"), 100);
  EXPECT_TRUE(loss.at("final").at("terms").contains("target_l2"));
  EXPECT_TRUE(loss.at("final").at("terms").contains("target_structure"));
  EXPECT_GT(loss.at("curve").size(), 10u);
  EXPECT_LE(final_loss, 0.5 * initial) << initial << " -> " << final_loss;
  const auto& m = report.at("metrics");
  EXPECT_GT(m.at("planned_vs_target").at("ssim").get<double>(), m.at("initial_vs_target").at("ssim").get<double>());
  EXPECT_LT(m.at("planned_vs_target").at("l1").get<double>(), m.at("initial_vs_target").at("l1").get<double>());

  const auto plan = nlohmann::json::parse(bytes_of(dir / "a" / "plan.json"));
  EXPECT_EQ(plan.at("strokes").size(), 100u);
  EXPECT_LE(plan.at("palette").size(), 12u);

  const auto r2 = plan_sunset(dir / "b");
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_EQ(bytes_of(dir / "a" / "plan.json"), bytes_of(dir / "b" / "plan.json"));
  EXPECT_EQ(bytes_of(dir / "a" / "planned.png"), bytes_of(dir / "b" / "planned.png"));

  // The renderer of `sfrida render` gives the same picture at the same width.
  const auto rr = run_sfrida({"render", "--plan", (dir / "a" / "plan.json").string(), "--out",
                              (dir / "render.png").string(), "--width", "256"});
  ASSERT_EQ(rr.status, 0) << rr.err;
  EXPECT_EQ(bytes_of(dir / "render.png"), bytes_of(dir / "a" / "planned.png"));
}

}  // namespace
}  // namespace sfrida::test
