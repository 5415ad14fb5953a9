// OTG: time-optimality (analytic S-curve, Bellman consistency, a dense
// numerical search), synchronisation, bad inputs and the cyclic update().
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "sim/otg/otg_random_cases.hpp"
#include "sfrida/otg/otg.hpp"

namespace sfrida::sim::test {
namespace {

/// The textbook duration of a rest-to-rest 7-segment S-curve over distance D.
double s_curve_duration(double D, double V, double A, double J) {
  D = std::abs(D);
  if (D == 0.0) return 0.0;
  // Time and distance to reach V from rest and come back to rest.
  const bool acc_plateau_at_V = V * J >= A * A;
  const double t_ramp = acc_plateau_at_V ? V / A + A / J : 2.0 * std::sqrt(V / J);
  const double d_full = V * t_ramp;
  if (D >= d_full) return D / V + t_ramp;
  // Peak velocity below V.
  if (D >= 2.0 * A * A * A / (J * J)) return A / J + std::sqrt(A * A / (J * J) + 4.0 * D / A);
  return 4.0 * std::cbrt(D / (2.0 * J));
}

OtgInput one_dof(double p0, double v0, double a0, double pt, double vt, double V, double A, double J) {
  OtgInput in = OtgInput::zeros(1);
  in.current_position = {p0};
  in.current_velocity = {v0};
  in.current_acceleration = {a0};
  in.target_position = {pt};
  in.target_velocity = {vt};
  in.max_velocity = {V};
  in.max_acceleration = {A};
  in.max_jerk = {J};
  return in;
}

TEST(Otg, RestToRestEqualsTheAnalyticSCurve) {
  OtgCaseGenerator gen(11);
  Otg otg(1);
  OtgTrajectory tr;
  for (int c = 0; c < 20000; ++c) {
    // Spread the distances over every regime (short, acceleration-limited, cruise).
    const double V = gen.uniform(0.1, 3.0), A = gen.uniform(0.2, 20.0), J = gen.uniform(1.0, 500.0);
    const double D = std::pow(10.0, gen.uniform(-5.0, 1.0)) * (gen.coin() ? 1.0 : -1.0);
    const OtgInput in = one_dof(0.3, 0.0, 0.0, 0.3 + D, 0.0, V, A, J);
    ASSERT_EQ(otg.calculate(in, tr), OtgResult::ok) << in.to_snippet();
    const double expected = s_curve_duration(D, V, A, J);
    EXPECT_NEAR(tr.duration(), expected, 1e-9 * std::max(1.0, expected)) << in.to_snippet();
  }
}

// Bellman: the tail of a time-optimal 1-DoF trajectory is time-optimal, so the
// solve from any state on it must take exactly the remaining time. A missed
// shorter profile, from the start or from the mid state, breaks the equality.
TEST(Otg, OneDofTailOfAnOptimalTrajectoryIsOptimal) {
  OtgCaseGenerator gen(12);
  Otg otg(1);
  OtgTrajectory tr, tail;
  int checked = 0;
  for (int c = 0; c < 20000; ++c) {
    const OtgInput in = gen.draw(1, static_cast<OtgCaseKind>(c % 3));
    ASSERT_EQ(otg.calculate(in, tr), OtgResult::ok) << in.to_snippet();
    const double t_mid = tr.duration() * gen.uniform(0.05, 0.95);
    // In the last jerk segment the remaining motion is a single ramp to a = 0,
    // reachable only from an exact one-parameter set of states: the round-off of
    // evaluating the mid state moves it off that set, and the optimal time
    // jumps (it is discontinuous there). Such mid states are skipped.
    const OtgDofProfile& pr = tr.profile(0);
    int last = 0;
    for (int k = 0; k < OtgDofProfile::segments; ++k)
      if (pr.duration[k] > 1e-12) last = k;
    if (t_mid >= pr.t[last]) continue;
    OtgInput mid = in;
    tr.at_time(t_mid, mid.current_position, mid.current_velocity, mid.current_acceleration);
    // Round-off can put the state a hair over a limit; such a state is rejected by design.
    if (otg.check(mid) != OtgResult::ok) continue;
    ASSERT_EQ(otg.calculate(mid, tail), OtgResult::ok) << mid.to_snippet();
    EXPECT_NEAR(tail.duration(), tr.duration() - t_mid, 1e-6) << "start:\n" << in.to_snippet() << "mid:\n" << mid.to_snippet();
    ++checked;
  }
  EXPECT_GT(checked, 15000);
}

/// Shortest duration found by a brute-force search over a family that is
/// larger than the solver's: ramp the acceleration at full jerk to any level
/// a1, then the fastest change to any velocity vm (ending at a = 0), cruise,
/// then the fastest change to vt. Profiles are simulated forward segment by
/// segment and must hold |v| <= vmax everywhere. The search scans a1 on a grid
/// and polishes the best cells by golden sections; for each a1 it finds every
/// no-cruise root in vm by bisection and the cruises at +-vmax.
struct BruteForce {
  double p0, v0, a0, pt, vt, V, A, J;
  static constexpr double inf = std::numeric_limits<double>::infinity();

  struct Sim {
    double t{}, p{}, v{}, a{};
    bool ok{true};
  };
  void ramp_to(Sim& s, double a_target) const {
    const double dt = std::abs(a_target - s.a) / J, j = a_target > s.a ? J : -J;
    if (s.a * a_target < 0.0) {  // velocity extremum where a crosses zero
      const double t0 = -s.a / j;
      if (std::abs(s.v + s.a * t0 + j * t0 * t0 / 2) > V + 1e-12) s.ok = false;
    }
    s.p += s.v * dt + s.a * dt * dt / 2 + j * dt * dt * dt / 6;
    s.v += s.a * dt + j * dt * dt / 2;
    s.a = a_target;
    s.t += dt;
  }
  void hold(Sim& s, double dt) const {
    s.p += s.v * dt + s.a * dt * dt / 2;
    s.v += s.a * dt;
    s.t += dt;
  }
  void change_to(Sim& s, double v_target) const {
    const double v_stop = s.v + s.a * std::abs(s.a) / (2 * J);
    const double sg = v_target >= v_stop ? 1.0 : -1.0;
    const double ap = std::sqrt(std::max(0.0, J * sg * (v_target - s.v) + s.a * s.a / 2));
    if (ap > A) {
      ramp_to(s, sg * A);
      hold(s, std::max(0.0, (sg * (v_target - s.v) - A * A / (2 * J)) / A));
    } else {
      ramp_to(s, sg * ap);
    }
    ramp_to(s, 0.0);
    if (std::abs(s.v) > V + 1e-12) s.ok = false;
  }
  /// No-cruise profile through a1 and vm: position error and duration.
  Sim run(double a1, double vm) const {
    Sim s{0.0, p0, v0, a0, true};
    ramp_to(s, a1);
    change_to(s, vm);
    change_to(s, vt);
    return s;
  }
  /// Shortest duration for one a1 (inf if none).
  double best_for(double a1) const {
    double best = inf;
    for (const double vm : {V, -V}) {
      const Sim s = run(a1, vm);
      const double cruise = (pt - s.p) / vm;
      if (s.ok && cruise >= 0.0) best = std::min(best, s.t + cruise);
    }
    const int nv = 400;
    double prev_v = -V;
    Sim prev = run(a1, prev_v);
    for (int iv = 1; iv <= nv; ++iv) {
      const double vm = -V + 2.0 * V * iv / nv;
      const Sim s = run(a1, vm);
      if ((s.p - pt < 0) != (prev.p - pt < 0)) {
        double lo = prev_v, hi = vm, flo = prev.p - pt;
        for (int it = 0; it < 200 && hi - lo > 1e-16; ++it) {
          const double mid = 0.5 * (lo + hi);
          const double fm = run(a1, mid).p - pt;
          if ((fm < 0) == (flo < 0)) {
            lo = mid;
            flo = fm;
          } else {
            hi = mid;
          }
        }
        const Sim r = run(a1, 0.5 * (lo + hi));
        if (r.ok && std::abs(r.p - pt) < 1e-9) best = std::min(best, r.t);
      }
      prev_v = vm;
      prev = s;
    }
    return best;
  }
  double solve() const {
    const int na = 200;
    std::vector<double> grid(na + 1), value(na + 1);
    double best = inf;
    for (int i = 0; i <= na; ++i) {
      grid[i] = -A + 2.0 * A * i / na;
      value[i] = best_for(grid[i]);
      best = std::min(best, value[i]);
    }
    best = std::min(best, best_for(a0));
    // Golden sections around every local minimum of the grid.
    for (int i = 0; i <= na; ++i) {
      if (!std::isfinite(value[i])) continue;
      if ((i > 0 && value[i - 1] < value[i]) || (i < na && value[i + 1] < value[i])) continue;
      double lo = grid[std::max(0, i - 1)], hi = grid[std::min(na, i + 1)];
      const double g = 0.5 * (std::sqrt(5.0) - 1.0);
      double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
      double f1 = best_for(x1), f2 = best_for(x2);
      for (int it = 0; it < 60; ++it) {
        if (f1 < f2) {
          hi = x2;
          x2 = x1;
          f2 = f1;
          x1 = hi - g * (hi - lo);
          f1 = best_for(x1);
        } else {
          lo = x1;
          x1 = x2;
          f1 = f2;
          x2 = lo + g * (hi - lo);
          f2 = best_for(x2);
        }
      }
      best = std::min({best, f1, f2});
    }
    return best;
  }
};

double brute_force_duration(const OtgInput& in) {
  const BruteForce b{in.current_position[0], in.current_velocity[0], in.current_acceleration[0], in.target_position[0],
                     in.target_velocity[0],  in.max_velocity[0],     in.max_acceleration[0],     in.max_jerk[0]};
  return b.solve();
}

TEST(Otg, SmallCasesMatchABruteForceSearch) {
  OtgCaseGenerator gen(13);
  Otg otg(1);
  OtgTrajectory tr;
  for (int c = 0; c < 12; ++c) {
    const OtgInput in = gen.draw(1, static_cast<OtgCaseKind>(c % 3));
    ASSERT_EQ(otg.calculate(in, tr), OtgResult::ok) << in.to_snippet();
    const double brute = brute_force_duration(in);
    // The search can only find feasible profiles: never shorter than the solver.
    EXPECT_GE(brute, tr.duration() - 1e-9) << in.to_snippet();
    EXPECT_NEAR(tr.duration(), brute, 1e-6) << in.to_snippet();
  }
}

TEST(Otg, DofsArriveTogetherAtTheSlowestDofsDuration) {
  OtgInput in = OtgInput::zeros(3);
  in.target_position = {1.0, 0.1, -0.5};
  in.max_velocity = {1.0, 1.0, 1.0};
  in.max_acceleration = {2.0, 2.0, 2.0};
  in.max_jerk = {10.0, 10.0, 10.0};
  Otg otg(3);
  OtgTrajectory tr;
  ASSERT_EQ(otg.calculate(in, tr), OtgResult::ok);
  EXPECT_NEAR(tr.duration(), s_curve_duration(1.0, 1.0, 2.0, 10.0), 1e-12);
  EXPECT_LT(tr.minimal_duration(1), tr.duration());
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(tr.profile(i).t[OtgDofProfile::segments], tr.duration(), 1e-12);
}

// A DoF that moves towards its target at speed must overshoot and come back;
// durations in between its direct and its reversing profile are blocked, and
// the common duration must skip them.
TEST(Otg, BlockedIntervalIsSkipped) {
  // DoF 0: fast towards the target, arriving with the target velocity quickly.
  // DoF 1: a slower rest-to-rest move whose duration falls into DoF 0's gap.
  OtgInput in = OtgInput::zeros(2);
  in.current_velocity = {0.9, 0.0};
  in.target_position = {0.45, 1.0};
  in.target_velocity = {0.9, 0.0};
  in.max_velocity = {1.0, 1.0};
  in.max_acceleration = {1.0, 2.0};
  in.max_jerk = {5.0, 5.0};
  Otg otg(2), one(1);
  OtgTrajectory tr, t0, t1;
  ASSERT_EQ(otg.calculate(in, tr), OtgResult::ok);
  std::vector<double> p(2), v(2), a(2);
  tr.at_time(tr.duration(), p, v, a);
  EXPECT_NEAR(p[0], 0.45, 1e-9);
  EXPECT_NEAR(v[0], 0.9, 1e-9);
  EXPECT_NEAR(p[1], 1.0, 1e-9);
  // DoF 0 arrives in 0.481 s at the earliest (speeding up) or 0.525 s at the
  // latest without reversing; otherwise it must slow down through zero and
  // come back, which takes at least 3.48 s. DoF 1 needs 1.9 s, inside the gap.
  EXPECT_NEAR(tr.minimal_duration(0), 0.480714, 1e-6);
  EXPECT_NEAR(tr.minimal_duration(1), 1.9, 1e-12);
  EXPECT_GT(tr.duration(), 3.4);
  EXPECT_LT(tr.duration(), 3.5);
  // The reversing profile: DoF 0's velocity goes negative on the way.
  bool reversed = false;
  for (int k = 0; k <= 200; ++k) {
    tr.at_time(tr.duration() * k / 200.0, p, v, a);
    reversed = reversed || v[0] < 0.0;
  }
  EXPECT_TRUE(reversed);
}

// Where no single family profile has the common duration, step 2 blends the
// jerks of two (docs/trajectory.md#step-2-blends-two-profiles). On seed 5 the
// first such case is the 2,661st 7-DoF draw; the blend must reach the target
// and hold every limit at dense samples, like any other profile.
TEST(Otg, BlendedStepTwoProfilesReachTheTargetWithinTheLimits) {
  OtgCaseGenerator gen(5);
  Otg otg(7);
  OtgTrajectory tr;
  int blended = 0;
  for (int c = 0; c < 6000; ++c) {
    const OtgInput in = gen.draw(7, static_cast<OtgCaseKind>(c % 3));
    ASSERT_EQ(otg.calculate(in, tr), OtgResult::ok) << in.to_snippet();
    for (std::size_t i = 0; i < 7; ++i) {
      const OtgDofProfile& pr = tr.profile(i);
      bool blend = false;
      for (int k = 0; k < OtgDofProfile::segments; ++k)
        blend = blend || (pr.jerk[k] != 0.0 && std::abs(pr.jerk[k]) != in.max_jerk[i]);
      if (!blend) continue;
      ++blended;
      const double V = in.max_velocity[i], A = in.max_acceleration[i], J = in.max_jerk[i];
      EXPECT_NEAR(pr.t[OtgDofProfile::segments], tr.duration(), 1e-12 * std::max(1.0, tr.duration()));
      for (int s = 0; s <= 2000; ++s) {
        std::vector<double> p(7), v(7), a(7), j(7);
        tr.at_time(tr.duration() * s / 2000, p, v, a, j);
        ASSERT_LE(std::abs(v[i]), V + 1e-12) << in.to_snippet();
        ASSERT_LE(std::abs(a[i]), A + 1e-12) << in.to_snippet();
        ASSERT_LE(std::abs(j[i]), J * (1.0 + 1e-15)) << in.to_snippet();
        if (s == 2000) {
          EXPECT_NEAR(p[i], in.target_position[i], 1e-8) << in.to_snippet();
          EXPECT_NEAR(v[i], in.target_velocity[i], 1e-8) << in.to_snippet();
          EXPECT_NEAR(a[i], 0.0, 1e-8) << in.to_snippet();
        }
      }
    }
  }
  EXPECT_GE(blended, 1);
}

TEST(Otg, BadInputsGiveStatusWords) {
  Otg otg(1);
  OtgTrajectory tr;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const OtgInput good = one_dof(0, 0, 0, 1, 0, 1, 1, 1);
  ASSERT_EQ(otg.calculate(good, tr), OtgResult::ok);
  struct Bad {
    OtgInput in;
    OtgResult expected;
  };
  const Bad bad[] = {
      {one_dof(0, 0, 0, 1, 0, 0, 1, 1), OtgResult::invalid_limit},
      {one_dof(0, 0, 0, 1, 0, 1, -1, 1), OtgResult::invalid_limit},
      {one_dof(0, 0, 0, 1, 0, 1, 1, nan), OtgResult::invalid_limit},
      {one_dof(0, 0, 0, 1, 0, inf, 1, 1), OtgResult::invalid_limit},
      {one_dof(nan, 0, 0, 1, 0, 1, 1, 1), OtgResult::invalid_state},
      {one_dof(0, 0, 0, inf, 0, 1, 1, 1), OtgResult::invalid_state},
      {one_dof(0, 0, nan, 1, 0, 1, 1, 1), OtgResult::invalid_state},
      {one_dof(0, 1.5, 0, 1, 0, 1, 1, 1), OtgResult::initial_state_out_of_limits},
      {one_dof(0, 0, 1.5, 1, 0, 1, 1, 1), OtgResult::initial_state_out_of_limits},
      {one_dof(0, 0.9, 0.9, 1, 0, 1, 1, 1), OtgResult::initial_state_out_of_limits},  // braking overshoots vmax
      {one_dof(0, 0, 0, 1, 1.2, 1, 1, 1), OtgResult::target_out_of_limits},
  };
  for (const Bad& b : bad) {
    EXPECT_EQ(otg.calculate(b.in, tr), b.expected) << b.in.to_snippet();
    EXPECT_THROW(otg.validate(b.in), std::invalid_argument);
  }
  OtgInput wrong = OtgInput::zeros(1);
  wrong.max_jerk = {1.0, 1.0};
  EXPECT_EQ(otg.calculate(wrong, tr), OtgResult::invalid_dofs);
  EXPECT_EQ(otg.calculate(OtgInput::zeros(2), tr), OtgResult::invalid_dofs);  // generator built for 1 DoF
  EXPECT_EQ(to_word(OtgResult::invalid_limit), "invalid_limit");
  try {
    otg.validate(one_dof(0, 0, 0, 1, 0, 1, 1, -2));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_jerk[0] = -2"), std::string::npos) << e.what();
  }
}

TEST(Otg, ExtremeButValidInputsNeitherCrashNorHang) {
  Otg otg(1);
  OtgTrajectory tr;
  const double tiny = 1e-9, huge = 1e6;
  // Each is reachable: the right answer is ok, with the duration the limits
  // give (lo, hi): analytic where there is a closed form.
  struct Extreme {
    OtgInput in;
    double lo, hi;
  };
  const Extreme cases[] = {
      {one_dof(0, 0, 0, 0, 0, 1, 1, 1), 0.0, 0.0},             // already there
      {one_dof(0, 0, 0, 1e-12, 0, 1, 1, 1), 0.0, 1e-3},        // a tiny move
      {one_dof(0, 0, 0, 1, 0, tiny, 1, 1), 1e9, 1e9 + 3.0},    // tiny velocity limit: 1 m at 1e-9 m/s
      {one_dof(0, 0, 0, 1, 0, 1, 1, huge), 2.0, 2.0 + 1e-5},   // huge jerk: the trapezoid, 1 s up, 1 s down
      // jerk-dominated: the symmetric jerk profile covers j T^3 / 32, so T = (32 * 1000)^(1/3)
      {one_dof(0, 0, 0, 1000, 0, huge, huge, 1), std::cbrt(32000.0) - 1e-6, std::cbrt(32000.0) + 1e-6},
      {one_dof(0, 1, 0, 0, -1, 1, 1, 1), 2.0, 4.0},            // reverse at full speed: at least the 2 s from +1 to -1 m/s
  };
  for (const Extreme& c : cases) {
    const OtgInput& in = c.in;
    ASSERT_EQ(otg.calculate(in, tr), OtgResult::ok) << in.to_snippet();
    std::printf("extreme case -> duration %.9g s\n", tr.duration());
    EXPECT_GE(tr.duration(), c.lo) << in.to_snippet();
    EXPECT_LE(tr.duration(), c.hi) << in.to_snippet();
    std::vector<double> p(1), v(1), a(1);
    tr.at_time(tr.duration(), p, v, a);
    EXPECT_NEAR(p[0], in.target_position[0], 1e-8 * std::max(1.0, std::abs(in.target_position[0]))) << in.to_snippet();
    EXPECT_NEAR(v[0], in.target_velocity[0], 1e-8) << in.to_snippet();
  }
}

TEST(Otg, UpdateFollowsTheTrajectoryCycleByCycle) {
  Otg otg(2, 0.004);
  OtgInput in = OtgInput::zeros(2);
  in.target_position = {0.5, -0.2};
  in.target_velocity = {0.1, 0.0};
  OtgOutput out;
  int cycles = 0, calculations = 0;
  OtgStatus st = OtgStatus::working;
  while (st == OtgStatus::working && cycles < 100000) {
    st = otg.update(in, out);
    calculations += out.new_calculation ? 1 : 0;
    in.current_position = out.new_position;
    in.current_velocity = out.new_velocity;
    in.current_acceleration = out.new_acceleration;
    ++cycles;
  }
  EXPECT_EQ(st, OtgStatus::finished);
  EXPECT_EQ(calculations, 1);
  EXPECT_NEAR(cycles * 0.004, out.trajectory.duration(), 0.004 + 1e-12);
  OtgInput bad = in;
  bad.max_velocity[0] = -1.0;
  EXPECT_EQ(otg.update(bad, out), OtgStatus::invalid_input);
  EXPECT_EQ(out.result, OtgResult::invalid_limit);
}

}  // namespace
}  // namespace sfrida::sim::test
