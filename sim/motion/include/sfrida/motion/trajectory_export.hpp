#pragma once
/// A sampled trajectory as a real xArm takes it (docs/trajectory.md#export-for-a-real-xarm):
/// joint positions at the controller's rate as CSV, the check of every sample
/// against a URDF's joint position and velocity limits, and the servo-mode
/// limits of UFactory's controller (command rate, step between two points).
#include <optional>
#include <string>

#include "sfrida/motion/trajectory_file.hpp"
#include "sfrida/robot/robot_model.hpp"

namespace sfrida::sim {

/// UFactory's servo mode (set_servo_angle_j): commands at most 250 Hz (more
/// are dropped), and two consecutive points at most 10 mm apart
/// (docs/trajectory.md#export-for-a-real-xarm, which cites the vendor's guide).
struct XarmServoLimits {
  static constexpr double max_rate_hz = 250.0;
  static constexpr double max_step_m = 0.010;
};

/// The first sample, in time order, where a joint leaves `limits`' URDF
/// limits: position outside [lower, upper], |qd| over the velocity limit, or
/// the position step from the previous sample faster than it (what a
/// controller streaming the positions sees). `quantity` is "position",
/// "velocity" or "velocity between samples".
struct JointLimitViolation {
  std::string joint;
  double t{};         ///< [s]
  std::string quantity;
  double value{};     ///< [rad] or [rad/s]
  double lower{}, upper{};  ///< the allowed interval [rad] or [rad/s]
};

/// Checks every sample of `traj` against `limits` (matched by joint name, in
/// order; InputError naming `limits.file` when they differ). A relative
/// slack of 1e-9 absorbs round-off.
std::optional<JointLimitViolation> find_joint_limit_violation(const TrajectoryFile& traj, const RobotModel& limits);

/// The largest |qd| / velocity limit over every sample and joint (1 = at the limit).
double peak_velocity_ratio(const TrajectoryFile& traj, const RobotModel& limits);

/// The largest TCP displacement between two consecutive samples [m], and the
/// time of the later one [s].
struct TcpStep {
  double distance{};
  double t{};
};
TcpStep largest_tcp_step(const TrajectoryFile& traj);

/// CSV of the joint positions: header `t_s,<joint>_rad,...`, one row per
/// sample, time with 6 decimals [s], positions with 9 [rad].
std::string joint_positions_csv(const TrajectoryFile& traj);

}  // namespace sfrida::sim
