#pragma once
// The random robot configurations shared by the IK tests and the robot
// benchmark, so speed is measured on the distribution that is tested.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "sfrida/robot/robot_model.hpp"

namespace sfrida::sim::test {

/// Configurations drawn inside the limits (the +-2 pi joints within +-pi, the
/// poses repeat beyond that).
inline JointVector random_q(const RobotModel& r, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  JointVector q(r.dof());
  for (int i = 0; i < r.dof(); ++i) {
    const auto& j = r.joints[static_cast<std::size_t>(i)];
    const double lo = std::max(j.lower, -std::numbers::pi), hi = std::min(j.upper, std::numbers::pi);
    q[i] = lo + (hi - lo) * u(rng);
  }
  return q;
}

}  // namespace sfrida::sim::test
