// Inverse kinematics: accuracy from nearby seeds (as along a brush path),
// success from random seeds with restarts, limits, determinism, the painting
// mode with a free spin, and the null-space pull towards the rest posture.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>

#include "sfrida/robot/brush_spec.hpp"
#include "sfrida/robot/ik.hpp"
#include "sfrida/robot/kinematics.hpp"
#include "sfrida/robot/robot_model.hpp"
#include "sim/robot/robot_random.hpp"

namespace sfrida::sim {
namespace {

const std::filesystem::path kModels = std::filesystem::path(SFRIDA_SOURCE_DIR) / "models";

RobotModel arm(const std::string& name) {
  RobotModel r = load_robot_model(kModels / (name + ".urdf"));
  attach_brush(r, load_brush(kModels, "round_8mm"));
  return r;
}

using test::random_q;

JointVector nearby(const RobotModel& r, const JointVector& q, double radius, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-radius, radius);
  JointVector s = q;
  for (int i = 0; i < r.dof(); ++i) s[i] += u(rng);
  return s.cwiseMax(r.lower_limits()).cwiseMin(r.upper_limits());
}

struct Errors {
  double p, r;
};
Errors pose_errors(const RobotModel& robot, const JointVector& q, const Eigen::Isometry3d& X) {
  KinematicsData d(robot);
  forward_kinematics(robot, d, q);
  return {(d.X_WT.translation() - X.translation()).norm(),
          std::abs(Eigen::AngleAxisd(X.linear() * d.X_WT.linear().transpose()).angle())};
}

class IkTest : public ::testing::TestWithParam<std::string> {};

TEST_P(IkTest, TenThousandPosesFromNearbySeeds) {
  const RobotModel r = arm(GetParam());
  IkSolver ik(r);
  KinematicsData d(r);
  std::mt19937_64 rng(42);
  int converged = 0;
  double worst_p = 0, worst_r = 0;
  constexpr int kCases = 10000;
  for (int k = 0; k < kCases; ++k) {
    const JointVector q_true = random_q(r, rng);
    forward_kinematics(r, d, q_true);
    const Eigen::Isometry3d X = d.X_WT;
    const JointVector seed = nearby(r, q_true, 0.05, rng);
    const IkResult res = ik.solve(X, seed);
    converged += res.ok();
    ASSERT_TRUE(within_limits(r, res.q));
    const Errors e = pose_errors(r, res.q, X);
    worst_p = std::max(worst_p, e.p);
    worst_r = std::max(worst_r, e.r);
    EXPECT_LE(e.p, 1e-6) << "case " << k;
    EXPECT_LE(e.r, 1e-6) << "case " << k;
  }
  std::printf("%s: nearby seeds: %d/%d converged, worst error %.3g m, %.3g rad\n", GetParam().c_str(), converged,
              kCases, worst_p, worst_r);
  EXPECT_EQ(converged, kCases);
}

TEST_P(IkTest, RandomSeedsWithRestartsSucceedAtLeast99Percent) {
  const RobotModel r = arm(GetParam());
  IkOptions o;
  o.restarts = 20;
  IkSolver ik(r, o);
  KinematicsData d(r);
  std::mt19937_64 rng(1234);
  int converged = 0, attempts = 0;
  constexpr int kCases = 1000;
  for (int k = 0; k < kCases; ++k) {
    forward_kinematics(r, d, random_q(r, rng));
    const Eigen::Isometry3d X = d.X_WT;
    const IkResult res = ik.solve(X, random_q(r, rng));
    ASSERT_TRUE(within_limits(r, res.q));
    attempts += res.attempts;
    if (res.ok()) {
      ++converged;
      const Errors e = pose_errors(r, res.q, X);
      EXPECT_LE(e.p, 1e-6);
      EXPECT_LE(e.r, 1e-6);
    }
  }
  const double rate = static_cast<double>(converged) / kCases;
  std::printf("%s: random seeds, 20 restarts: success %.1f%% (%d/%d), %.2f attempts a pose\n", GetParam().c_str(),
              100.0 * rate, converged, kCases, static_cast<double>(attempts) / kCases);
  RecordProperty("success_rate", std::to_string(rate));
  EXPECT_GE(rate, 0.99);
}

TEST_P(IkTest, BrushNormalModeKeepsTheSpinOfTheSeed) {
  const RobotModel r = arm(GetParam());
  IkSolver ik(r);
  KinematicsData d(r);
  std::mt19937_64 rng(5);
  const int n = r.dof();
  for (int k = 0; k < 2000; ++k) {
    const JointVector q_true = random_q(r, rng);
    forward_kinematics(r, d, q_true);
    const Eigen::Vector3d p = d.X_WT.translation();
    const Eigen::Vector3d axis = d.X_WT.linear().col(2);
    const JointVector seed = nearby(r, q_true, 0.05, rng);
    const IkResult res = ik.solve_axis(p, axis, seed);
    ASSERT_TRUE(res.ok()) << "case " << k;
    ASSERT_TRUE(within_limits(r, res.q));
    forward_kinematics(r, d, res.q);
    EXPECT_LE((d.X_WT.translation() - p).norm(), 1e-6);
    EXPECT_LE(std::acos(std::min(1.0, d.X_WT.linear().col(2).dot(axis))), 1e-6);
    // The free rotation about the brush axis is the last joint's (the brush is on
    // its axis): the solver leaves it where the seed had it.
    EXPECT_NEAR(res.q[n - 1], seed[n - 1], 1e-12);
  }
}

TEST_P(IkTest, DeterministicAndIndependentOfEarlierCalls) {
  const RobotModel r = arm(GetParam());
  IkOptions o;
  o.restarts = 10;
  IkSolver a(r, o), b(r, o);
  KinematicsData d(r);
  std::mt19937_64 rng(9);
  forward_kinematics(r, d, random_q(r, rng));
  const Eigen::Isometry3d X = d.X_WT;
  const JointVector seed = random_q(r, rng);
  const IkResult first = a.solve(X, seed);
  for (int k = 0; k < 5; ++k) (void)a.solve(X, random_q(r, rng));  // other work in between
  const IkResult again = a.solve(X, seed);
  const IkResult other = b.solve(X, seed);
  for (int i = 0; i < r.dof(); ++i) {
    EXPECT_EQ(first.q[i], again.q[i]);
    EXPECT_EQ(first.q[i], other.q[i]);
  }
  EXPECT_EQ(first.iterations, other.iterations);
}

TEST_P(IkTest, UnreachableAndInvalidTargetsAreStatusesNotThrows) {
  const RobotModel r = arm(GetParam());
  IkOptions o;
  o.restarts = 3;
  IkSolver ik(r, o);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(1.5, 0, 0.3);
  const JointVector rest = ik.rest();
  const IkResult res = ik.solve(far, rest);
  EXPECT_EQ(res.status, IkStatus::not_converged);
  EXPECT_TRUE(within_limits(r, res.q));
  EXPECT_GT(res.position_error, 0.5);
  Eigen::Isometry3d bad = far;
  bad.translation().x() = std::nan("");
  EXPECT_EQ(ik.solve(bad, rest).status, IkStatus::invalid_input);
  EXPECT_EQ(ik.solve_axis(Eigen::Vector3d(0.3, 0, 0.1), Eigen::Vector3d::Zero(), rest).status, IkStatus::invalid_input);
  EXPECT_EQ(ik.solve(far, JointVector::Zero(3)).status, IkStatus::invalid_input);
}

TEST_P(IkTest, SeedsOutsideTheLimitsAreClampedAndTheResultStaysInside) {
  const RobotModel r = arm(GetParam());
  IkSolver ik(r);
  KinematicsData d(r);
  JointVector q = JointVector::Zero(r.dof());
  q[1] = 2.0944;  // j2 on its upper limit: the target needs it there
  q[3] = r.joints[3].lower + 0.3;
  forward_kinematics(r, d, q);
  JointVector seed = q;
  seed[1] = 3.0;  // outside
  const IkResult res = ik.solve(d.X_WT, seed);
  EXPECT_TRUE(res.ok());
  EXPECT_TRUE(within_limits(r, res.q));
}

INSTANTIATE_TEST_SUITE_P(Arms, IkTest, ::testing::Values("xarm7", "xarm6"));

TEST(IkNullSpace, SetRestRejectsAWrongSizedPostureAndKeepsTheOldOne) {
  const RobotModel r = arm("xarm7");
  IkSolver ik(r);
  const JointVector before = ik.rest();
  EXPECT_THROW(ik.set_rest(JointVector::Zero(6)), std::invalid_argument);
  EXPECT_THROW(ik.set_rest(JointVector()), std::invalid_argument);
  EXPECT_EQ(ik.rest(), before);
  JointVector q = JointVector::Constant(7, 0.1);
  ik.set_rest(q);
  EXPECT_EQ(ik.rest(), q);
}

TEST(IkNullSpace, RepeatedSolvesDriftTowardsTheRestPostureOnTheSevenDofArm) {
  const RobotModel r = arm("xarm7");
  IkSolver ik(r);
  KinematicsData d(r);
  JointVector q(7);
  q << 0.4, 0.3, 1.2, 1.5, -0.8, 1.0, 0.2;  // elbow rolled away from rest (j3 = 1.2)
  forward_kinematics(r, d, q);
  const Eigen::Isometry3d X = d.X_WT;
  const double before = (q - ik.rest()).norm();
  // Perturb the target a little each time, as a path would, so the pull acts.
  JointVector s = q;
  for (int k = 0; k < 200; ++k) {
    Eigen::Isometry3d Xk = X;
    Xk.translation().x() += (k % 2 == 0 ? 1e-3 : 0.0);
    const IkResult res = ik.solve(Xk, s);
    ASSERT_TRUE(res.ok());
    s = res.q;
  }
  const IkResult res = ik.solve(X, s);
  ASSERT_TRUE(res.ok());
  const double after = (res.q - ik.rest()).norm();
  std::printf("xarm7 null space: |q - rest| %.3f -> %.3f rad at the same pose\n", before, after);
  EXPECT_LT(after, before - 0.2);
  const Errors e = pose_errors(r, res.q, X);
  EXPECT_LE(e.p, 1e-9);
  // Without the pull, the posture stays where it was.
  IkOptions o;
  o.nullspace_gain = 0.0;
  IkSolver plain(r, o);
  s = q;
  for (int k = 0; k < 200; ++k) {
    Eigen::Isometry3d Xk = X;
    Xk.translation().x() += (k % 2 == 0 ? 1e-3 : 0.0);
    s = plain.solve(Xk, s).q;
  }
  EXPECT_LT((plain.solve(X, s).q - q).norm(), 0.05);
}

}  // namespace
}  // namespace sfrida::sim
