// Kinematics speed of the xArm7 with the default brush: FK, Jacobian, IK from
// a nearby seed (as along a brush path) and from random seeds with restarts.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <vector>

#include "sfrida/robot/brush_spec.hpp"
#include "sfrida/robot/ik.hpp"
#include "sfrida/robot/kinematics.hpp"
#include "sfrida/robot/robot_model.hpp"
#include "sim/robot/robot_random.hpp"

namespace sfrida::sim {
namespace {

const std::filesystem::path kModels = std::filesystem::path(SFRIDA_SOURCE_DIR) / "models";

RobotModel xarm7() {
  RobotModel r = load_robot_model(kModels / "xarm7.urdf");
  attach_brush(r, load_brush(kModels, "round_8mm"));
  return r;
}

using test::random_q;

struct Case {
  Eigen::Isometry3d X;
  JointVector seed;
};

// The same distribution as tests/sim/ik_test.cpp: targets from random
// configurations, seeds within 0.05 rad (nearby) or drawn anew (random).
std::vector<Case> cases(const RobotModel& r, bool nearby, int n) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  KinematicsData d(r);
  std::vector<Case> out;
  for (int k = 0; k < n; ++k) {
    const JointVector q = random_q(r, rng);
    forward_kinematics(r, d, q);
    JointVector s = q;
    if (nearby) {
      for (int i = 0; i < r.dof(); ++i) s[i] += u(rng);
      s = s.cwiseMax(r.lower_limits()).cwiseMin(r.upper_limits());
    } else {
      s = random_q(r, rng);
    }
    out.push_back({d.X_WT, s});
  }
  return out;
}

void BM_Xarm7ForwardKinematics(benchmark::State& state) {
  const RobotModel r = xarm7();
  KinematicsData d(r);
  std::mt19937_64 rng(1);
  std::vector<JointVector> qs;
  for (int k = 0; k < 256; ++k) qs.push_back(random_q(r, rng));
  std::size_t k = 0;
  for (auto _ : state) {
    forward_kinematics(r, d, qs[k++ & 255]);
    benchmark::DoNotOptimize(d.X_WT);
  }
}
BENCHMARK(BM_Xarm7ForwardKinematics);

void BM_Xarm7Jacobian(benchmark::State& state) {
  const RobotModel r = xarm7();
  KinematicsData d(r);
  Jacobian J(6, r.dof());
  std::mt19937_64 rng(2);
  forward_kinematics(r, d, random_q(r, rng));
  for (auto _ : state) {
    jacobian(r, d, J);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_Xarm7Jacobian);

void BM_Xarm7ForwardKinematicsAndJacobian(benchmark::State& state) {
  const RobotModel r = xarm7();
  KinematicsData d(r);
  Jacobian J(6, r.dof());
  std::mt19937_64 rng(3);
  std::vector<JointVector> qs;
  for (int k = 0; k < 256; ++k) qs.push_back(random_q(r, rng));
  std::size_t k = 0;
  for (auto _ : state) {
    forward_kinematics(r, d, qs[k++ & 255]);
    jacobian(r, d, J);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_Xarm7ForwardKinematicsAndJacobian);

void run_ik(benchmark::State& state, bool nearby, int restarts) {
  const RobotModel r = xarm7();
  IkOptions o;
  o.restarts = restarts;
  IkSolver ik(r, o);
  const auto cs = cases(r, nearby, 1000);
  std::size_t k = 0;
  long ok = 0, total = 0, iterations = 0;
  for (auto _ : state) {
    const Case& c = cs[k++ % cs.size()];
    const IkResult res = ik.solve(c.X, c.seed);
    ok += res.ok();
    iterations += res.iterations;
    ++total;
    benchmark::DoNotOptimize(res.q);
  }
  state.counters["success_rate"] = static_cast<double>(ok) / static_cast<double>(total);
  state.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(total);
}

void BM_Xarm7IkNearbySeed(benchmark::State& state) { run_ik(state, true, 0); }
BENCHMARK(BM_Xarm7IkNearbySeed)->Unit(benchmark::kMicrosecond);

void BM_Xarm7IkRandomSeed20Restarts(benchmark::State& state) { run_ik(state, false, 20); }
BENCHMARK(BM_Xarm7IkRandomSeed20Restarts)->Unit(benchmark::kMicrosecond);

void BM_Xarm7IkBrushNormalNearbySeed(benchmark::State& state) {
  const RobotModel r = xarm7();
  IkSolver ik(r);
  const auto cs = cases(r, true, 1000);
  std::size_t k = 0;
  long ok = 0, total = 0;
  for (auto _ : state) {
    const Case& c = cs[k++ % cs.size()];
    const IkResult res = ik.solve_axis(c.X.translation(), c.X.linear().col(2), c.seed);
    ok += res.ok();
    ++total;
    benchmark::DoNotOptimize(res.q);
  }
  state.counters["success_rate"] = static_cast<double>(ok) / static_cast<double>(total);
}
BENCHMARK(BM_Xarm7IkBrushNormalNearbySeed)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace sfrida::sim
