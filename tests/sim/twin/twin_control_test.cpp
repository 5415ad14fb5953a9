// The arm's control on the twin (docs/twin.md#control): the tracking error
// during a stroke, the bristle hinges under press, and the joint torque
// limits that actuators and feed-forward share.
#include <cstdio>
#include <vector>

#include "sim/twin/twin_test_util.hpp"

namespace sfrida::sim::test {
namespace {

class TwinControl : public TwinTest {
 protected:
// The arm held at home for `seconds`: one travel segment.
static TwinTrajectory hold_at_home(const Twin& twin, double seconds) {
  TwinTrajectory t;
  t.dt = kTwinSamplePeriod;
  t.dof = twin.config().robot.dof();
  const auto n = static_cast<std::size_t>(seconds / t.dt) + 1;
  for (std::size_t i = 0; i < n; ++i)
    for (int j = 0; j < t.dof; ++j) {
      t.q.push_back(twin.config().home[static_cast<std::size_t>(j)]);
      t.qd.push_back(0.0);
      t.qdd.push_back(0.0);
    }
  t.segments.push_back({SegmentKind::travel, -1, -1, 0, n});
  return t;
}

// One stroke of the painting routine at press depth z: the run's statistics.
static TwinStats one_stroke_at(double z) {
  const planner::Plan plan = one_stroke_plan(0.12, 0.10, 0.3, 0.05, z);
  Twin twin(config_for(plan));
  const TwinTrajectory traj = routine_for(twin, plan);
  const TwinRunResult r = twin.run(traj, 0, traj.segments.size(), 0.0);
  EXPECT_EQ(r.status, TwinStatus::ok) << r.message;
  return twin.stats();
}
};

TEST_F(TwinControl, TrackingErrorStaysWithinItsBoundDuringAStroke) {
  const TwinStats s = one_stroke_at(0.5);
  std::printf("one stroke at z 0.5: tracking error max %.2f mrad, rms %.3f mrad; %ld of %ld joint-steps "
              "at the torque limit (largest demand %.2f x effort)\n",
              1e3 * s.max_tracking_error, 1e3 * s.rms_tracking_error(), s.effort_clamped_steps, 7 * s.steps,
              s.max_effort_demand);
  ASSERT_GT(s.tracking_samples, 0);
  // Measured 0.62 mrad max and 0.093 mrad rms, no joint-step at the limit
  // (largest demand 0.76 x effort), with the velocity gain as implicit joint
  // damping; 2.97 and 0.48 mrad, 8629 clamped steps, when Euler integrated it
  // explicitly and the servos rang. Bounded at about twice that.
  EXPECT_LT(s.max_tracking_error, 1.3e-3);
  EXPECT_LT(s.rms_tracking_error(), 0.2e-3);
  EXPECT_EQ(s.effort_clamped_steps, 0);
  EXPECT_LT(s.max_effort_demand, 0.95);
}

TEST_F(TwinControl, BristleHingesDeflectUnderPressAndHardlyInTheAir) {
  const planner::Plan plan = one_stroke_plan();
  Twin air(config_for(plan));
  const TwinTrajectory hold = hold_at_home(air, 0.5);
  ASSERT_EQ(air.run(hold, 0, 1, 0.0).status, TwinStatus::ok);
  const double in_air = air.stats().max_bristle_bend;
  const double shallow = one_stroke_at(0.2).max_bristle_bend, deep = one_stroke_at(0.9).max_bristle_bend;
  std::printf("largest bristle hinge angle: held in the air %.4f rad, stroke at z 0.2 %.3f rad, at z 0.9 %.3f rad\n",
              in_air, shallow, deep);
  // Measured 0.0004 rad in the air, 0.19 rad at z 0.2, 0.46 rad at z 0.9.
  EXPECT_LT(in_air, 0.01);
  EXPECT_GT(shallow, 0.1);
  EXPECT_GT(deep, 1.5 * shallow);
}

TEST_F(TwinControl, FeedForwardGivesWayAtTheJointTorqueLimits) {
  const planner::Plan plan = one_stroke_plan();
  Twin standard(config_for(plan));
  ASSERT_EQ(standard.run(hold_at_home(standard, 0.5), 0, 1, 0.0).status, TwinStatus::ok);
  // The shoulder (joint2) with a tenth of its 50 N m: gravity at home needs more.
  TwinConfig weak_config = config_for(plan);
  weak_config.robot.joints[1].effort = 5.0;
  Twin weak(weak_config);
  const TwinRunResult r = weak.run(hold_at_home(weak, 0.5), 0, 1, 0.0);
  const TwinStats& s = standard.stats();
  const TwinStats& w = weak.stats();
  std::printf("held at home 0.5 s: standard %ld clamped joint-steps, largest demand %.2f x effort, tracking max "
              "%.2f mrad; shoulder at 5 N m: %ld clamped (first at %.3f s), largest demand %.1f x, tracking max %.1f mrad\n",
              s.effort_clamped_steps, s.max_effort_demand, 1e3 * s.max_tracking_error, w.effort_clamped_steps,
              w.first_effort_clamp_time, w.max_effort_demand, 1e3 * w.max_tracking_error);
  // The standard arm holds home (measured 1.5 mrad; the limit binds now and then while the
  // servos ring: 404 joint-steps, demand 1.24 x; without the clamp the same hold demanded 1.16 x).
  EXPECT_LT(s.max_tracking_error, 3e-3);
  // The weak shoulder cannot hold the arm: the feed-forward is clamped from the first step
  // and the arm sags (measured 402 mrad; unclamped, the feed-forward held it to 1.0 mrad).
  EXPECT_GT(w.effort_clamped_steps, s.effort_clamped_steps + 100);
  EXPECT_GE(w.first_effort_clamp_time, 0.0);
  EXPECT_LT(w.first_effort_clamp_time, 0.01);
  EXPECT_GT(w.max_effort_demand, 2.0);
  EXPECT_GT(w.max_tracking_error, 0.1);
  EXPECT_GT(w.max_tracking_error, 50.0 * s.max_tracking_error);
  std::printf("weak shoulder run: %s\n", r.status == TwinStatus::ok ? "ok" : r.message.c_str());
}

}  // namespace
}  // namespace sfrida::sim::test
