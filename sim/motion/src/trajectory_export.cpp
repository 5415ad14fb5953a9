// Export of a sampled trajectory for a real xArm (sfrida/motion/trajectory_export.hpp,
// docs/trajectory.md#export-for-a-real-xarm).
#include "sfrida/motion/trajectory_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sfrida/core/error.hpp"

namespace sfrida::sim {
namespace {

constexpr double kSlack = 1e-9;  // relative, for round-off in files written with 17 digits

void require_same_joints(const TrajectoryFile& traj, const RobotModel& limits) {
  const auto names = limits.joint_names();
  if (names != traj.joint_names) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw InputError(limits.file, "joints", "are " + list + "; the trajectory's joints differ (another robot?)");
  }
}

bool outside(double value, double lo, double hi) {
  const double slack = kSlack * std::max({1.0, std::abs(lo), std::abs(hi)});
  return value < lo - slack || value > hi + slack;
}

}  // namespace

std::optional<JointLimitViolation> find_joint_limit_violation(const TrajectoryFile& traj, const RobotModel& limits) {
  require_same_joints(traj, limits);
  const std::size_t dof = traj.joint_names.size();
  for (std::size_t k = 0; k < traj.samples.size(); ++k) {
    const TrajectorySample& s = traj.samples[k];
    for (std::size_t j = 0; j < dof; ++j) {
      const RobotJoint& lim = limits.joints[j];
      if (outside(s.q[j], lim.lower, lim.upper))
        return JointLimitViolation{lim.name, s.t, "position", s.q[j], lim.lower, lim.upper};
      if (outside(s.qd[j], -lim.velocity, lim.velocity))
        return JointLimitViolation{lim.name, s.t, "velocity", s.qd[j], -lim.velocity, lim.velocity};
      if (k == 0) continue;
      const TrajectorySample& prev = traj.samples[k - 1];
      const double dt = s.t - prev.t;
      if (dt <= 0.0) continue;  // a repeated end sample carries no motion
      const double step_speed = (s.q[j] - prev.q[j]) / dt;
      if (outside(step_speed, -lim.velocity, lim.velocity))
        return JointLimitViolation{lim.name, s.t, "velocity between samples", step_speed, -lim.velocity, lim.velocity};
    }
  }
  return std::nullopt;
}

double peak_velocity_ratio(const TrajectoryFile& traj, const RobotModel& limits) {
  require_same_joints(traj, limits);
  double peak = 0.0;
  for (const auto& s : traj.samples)
    for (std::size_t j = 0; j < s.qd.size(); ++j) peak = std::max(peak, std::abs(s.qd[j]) / limits.joints[j].velocity);
  return peak;
}

TcpStep largest_tcp_step(const TrajectoryFile& traj) {
  TcpStep step;
  for (std::size_t k = 1; k < traj.samples.size(); ++k) {
    const auto& a = traj.samples[k - 1].tcp;
    const auto& b = traj.samples[k].tcp;
    const double d = std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) + (b[2] - a[2]) * (b[2] - a[2]));
    if (d > step.distance) step = {d, traj.samples[k].t};
  }
  return step;
}

std::string joint_positions_csv(const TrajectoryFile& traj) {
  std::string text = "t_s";
  for (const auto& n : traj.joint_names) text += "," + n + "_rad";
  text += "\n";
  char buf[32];
  for (const auto& s : traj.samples) {
    std::snprintf(buf, sizeof buf, "%.6f", s.t);
    text += buf;
    for (const double q : s.q) {
      std::snprintf(buf, sizeof buf, ",%.9f", q);
      text += buf;
    }
    text += "\n";
  }
  return text;
}

}  // namespace sfrida::sim
