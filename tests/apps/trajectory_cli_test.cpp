// `sfrida trajectory` as the export for a real xArm (docs/trajectory.md#export-for-a-real-xarm):
// joint positions at the controller's 250 Hz as CSV and in the JSON with its
// units, every sample within the URDF's limits, and exit 2 naming the joint
// and the time when a URDF's limits are broken (the first violation found by
// an independent scan of the written trajectory), or when the CSV would break
// the servo mode's rate or 10 mm step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"
#include "apps/plan_fixture.hpp"
#include "sfrida/motion/trajectory_file.hpp"
#include "sfrida/robot/robot_model.hpp"
#include "sfrida/stroke/plan.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<double> numbers_of(const std::string& row) {
  std::vector<double> out;
  std::istringstream in(row);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(std::stod(cell));
  return out;
}

// The value after "key " on stdout.
double printed(const std::string& out, const std::string& key) {
  const auto at = out.find(key + " ");
  EXPECT_NE(at, std::string::npos) << key << " not in " << out;
  return at == std::string::npos ? -1.0 : std::stod(out.substr(at + key.size() + 1));
}

std::string t_text(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", t);
  return buf;
}

class TrajectoryExport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fresh_dir("trajectory_export"));
    write_three_stroke_plan(*dir_ / "plan.json");
    const auto r = run_sfrida({"trajectory", "--plan", plan_file(), "--out", (*dir_ / "traj.json").string(), "--csv",
                               (*dir_ / "joints.csv").string()});
    ASSERT_EQ(r.status, 0) << r.err;
    out_ = new std::string(r.out);
    traj_ = new sim::TrajectoryFile(sim::read_trajectory(*dir_ / "traj.json"));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete out_;
    delete traj_;
  }
  static std::string plan_file() { return (*dir_ / "plan.json").string(); }
  // models/xarm7.urdf with `from` replaced by `to` everywhere.
  static fs::path urdf_with(const std::string& name, const std::string& from, const std::string& to) {
    std::string text = slurp(source_path("models/xarm7.urdf"));
    std::size_t n = 0;
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()), ++n)
      text.replace(at, from.size(), to);
    EXPECT_GT(n, 0u) << from;
    const fs::path p = *dir_ / name;
    write_text(p, text);
    return p;
  }
  static fs::path* dir_;
  static std::string* out_;
  static sim::TrajectoryFile* traj_;
};
fs::path* TrajectoryExport::dir_ = nullptr;
std::string* TrajectoryExport::out_ = nullptr;
sim::TrajectoryFile* TrajectoryExport::traj_ = nullptr;

TEST_F(TrajectoryExport, JointPositionsAtTheControllerRateInCsvAndJsonWithUnits) {
  const sim::TrajectoryFile& f = *traj_;
  EXPECT_EQ(f.rate, 250.0);
  ASSERT_GT(f.samples.size(), 100u);
  const auto json = nlohmann::json::parse(slurp(*dir_ / "traj.json"));
  EXPECT_EQ(json.at("units").at("q"), "rad");
  EXPECT_EQ(json.at("units").at("qd"), "rad/s");
  EXPECT_EQ(json.at("units").at("t"), "s");
  const auto rows = lines_of(slurp(*dir_ / "joints.csv"));
  ASSERT_EQ(rows.size(), f.samples.size() + 1);
  EXPECT_EQ(rows[0], "t_s,joint1_rad,joint2_rad,joint3_rad,joint4_rad,joint5_rad,joint6_rad,joint7_rad");
  double worst_q = 0.0, worst_t = 0.0;
  for (std::size_t k = 0; k < f.samples.size(); ++k) {
    const auto v = numbers_of(rows[k + 1]);
    ASSERT_EQ(v.size(), 8u) << rows[k + 1];
    worst_t = std::max(worst_t, std::abs(v[0] - f.samples[k].t));
    if (k + 1 < f.samples.size()) {
      EXPECT_NEAR(v[0], static_cast<double>(k) / 250.0, 1e-6) << k;
    }
    for (int j = 0; j < 7; ++j) worst_q = std::max(worst_q, std::abs(v[j + 1] - f.samples[k].q[j]));
  }
  EXPECT_LE(worst_t, 5e-7);
  EXPECT_LE(worst_q, 5e-10);  // 9 decimals

  // Every sample within the URDF's limits, checked here independently of the program.
  const sim::RobotModel urdf = sim::load_robot_model(source_path("models/xarm7.urdf"));
  double peak = 0.0;
  for (std::size_t k = 0; k < f.samples.size(); ++k)
    for (int j = 0; j < 7; ++j) {
      const auto& lim = urdf.joints[j];
      EXPECT_GE(f.samples[k].q[j], lim.lower);
      EXPECT_LE(f.samples[k].q[j], lim.upper);
      peak = std::max(peak, std::abs(f.samples[k].qd[j]) / lim.velocity);
      if (k > 0) {
        const double step = (f.samples[k].q[j] - f.samples[k - 1].q[j]) / (f.samples[k].t - f.samples[k - 1].t);
        EXPECT_LE(std::abs(step), lim.velocity) << "joint " << j << " at " << f.samples[k].t;
      }
    }
  // The routine plans at 0.9 of the URDF speed and rides it on travel (docs/trajectory.md).
  EXPECT_NEAR(printed(*out_, "peak_velocity_ratio"), peak, 1e-4);
  EXPECT_LE(peak, 0.9 + 1e-6);
  EXPECT_GE(peak, 0.5);
  // The largest TCP step between samples, recomputed here from the poses.
  double step = 0.0;
  for (std::size_t k = 1; k < f.samples.size(); ++k) {
    double d2 = 0.0;
    for (int i = 0; i < 3; ++i) d2 += std::pow(f.samples[k].tcp[i] - f.samples[k - 1].tcp[i], 2);
    step = std::max(step, std::sqrt(d2));
  }
  EXPECT_NEAR(printed(*out_, "max_tcp_step_mm"), step * 1e3, 1e-3);
  EXPECT_GT(step, 1e-4);

  // Same plan, same bytes.
  const fs::path again = *dir_ / "again.csv";
  ASSERT_EQ(run_sfrida({"trajectory", "--plan", plan_file(), "--out", (*dir_ / "again.json").string(), "--csv",
                        again.string()}).status, 0);
  EXPECT_EQ(slurp(again), slurp(*dir_ / "joints.csv"));
  EXPECT_EQ(slurp(*dir_ / "again.json"), slurp(*dir_ / "traj.json"));
}

TEST_F(TrajectoryExport, AUrdfWhoseVelocityLimitIsBrokenExitsTwoNamingTheJointAndTime) {
  constexpr double kLimit = 1.0;  // [rad/s] a real arm in a reduced mode
  const fs::path urdf = urdf_with("slow.urdf", "velocity=\"3.14\"", "velocity=\"1.0\"");
  // The first sample (in time, then joint order) that breaks it, found here.
  std::optional<std::pair<std::size_t, int>> first;
  const auto& s = traj_->samples;
  for (std::size_t k = 0; k < s.size() && !first; ++k)
    for (int j = 0; j < 7 && !first; ++j) {
      const bool fast = std::abs(s[k].qd[j]) > kLimit * (1 + 1e-9) ||
                        (k > 0 && std::abs((s[k].q[j] - s[k - 1].q[j]) / (s[k].t - s[k - 1].t)) > kLimit * (1 + 1e-9));
      if (fast) first = {k, j};
    }
  ASSERT_TRUE(first) << "the routine never exceeds 1 rad/s";
  const fs::path out = *dir_ / "slow.json", csv = *dir_ / "slow.csv";
  const auto r = run_sfrida({"trajectory", "--plan", plan_file(), "--out", out.string(), "--csv", csv.string(),
                             "--limits-urdf", urdf.string()});
  EXPECT_EQ(r.status, 2) << r.err;
  const std::string where = "joint" + std::to_string(first->second + 1) + " at t = " + t_text(s[first->first].t) + " s";
  EXPECT_NE(r.err.find("slow.urdf: " + where + ": velocity"), std::string::npos) << where << "\n" << r.err;
  EXPECT_NE(r.err.find("outside the URDF's limits [-1, 1] rad/s"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(csv));
}

TEST_F(TrajectoryExport, AUrdfWhosePositionLimitIsBrokenExitsTwoNamingTheJointAndTime) {
  const auto& s = traj_->samples;
  double top = -1e9;
  for (const auto& x : s) top = std::max(top, x.q[1]);
  const double upper = top - 0.05;  // joint2's upper limit just under what the routine reaches
  char text[64];
  std::snprintf(text, sizeof text, "upper=\"%.6f\"", upper);
  const fs::path urdf = urdf_with("short.urdf", "upper=\"2.0944\"", text);
  std::size_t first = 0;
  while (first < s.size() && s[first].q[1] <= std::stod(text + 7)) ++first;
  ASSERT_LT(first, s.size());
  const auto r = run_sfrida({"trajectory", "--plan", plan_file(), "--out", (*dir_ / "short.json").string(),
                             "--limits-urdf", urdf.string()});
  EXPECT_EQ(r.status, 2) << r.err;
  const std::string where = "joint2 at t = " + t_text(s[first].t) + " s: position ";
  EXPECT_NE(r.err.find(where), std::string::npos) << where << "\n" << r.err;
  EXPECT_FALSE(fs::exists(*dir_ / "short.json"));
}

TEST_F(TrajectoryExport, BadExportsExitTwoNamingWhatIsWrong) {
  struct Case {
    std::vector<std::string> extra;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--csv", (*dir_ / "c1.csv").string(), "--rate", "300"}, "--rate = 300: --csv is for the xArm controller, which takes at most 250 Hz"},
      {{"--csv", (*dir_ / "c2.csv").string(), "--rate", "5"}, "mm between two samples at t = "},
      {{"--limits-urdf", source_path("models/xarm6.urdf").string()}, "xarm6.urdf: joints: are joint1, joint2"},
      {{"--limits-urdf", (*dir_ / "none.urdf").string()}, "none.urdf"},
  };
  int k = 0;
  for (const auto& c : cases) {
    const fs::path out = *dir_ / "bad" / std::to_string(k++);
    fs::create_directories(out.parent_path());
    std::vector<std::string> args = {"trajectory", "--plan", plan_file(), "--out", out.string()};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const auto r = run_sfrida(args);
    EXPECT_EQ(r.status, 2) << c.message << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.message << "\nstderr: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.message;
  }
  // The JSON alone is for inspection: any rate.
  EXPECT_EQ(run_sfrida({"trajectory", "--plan", plan_file(), "--out", (*dir_ / "slow_rate.json").string(), "--rate",
                        "5"}).status, 0);
}

}  // namespace
}  // namespace sfrida::test
