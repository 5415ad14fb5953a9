#pragma once
/// Forward kinematics of every link frame and of the TCP, the geometric
/// Jacobian and the manipulability. Allocation-free: RobotModel is const,
/// KinematicsData is preallocated scratch reused from call to call.
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sfrida/robot/robot_model.hpp"

namespace sfrida::sim {

/// Results of forward_kinematics(), all in the world (base) frame W.
struct KinematicsData {
  KinematicsData() = default;
  explicit KinematicsData(const RobotModel& robot);
  int dof{};  ///< number of joints the data was sized for
  /// Link frames: X_WL[0] is the base link (identity), X_WL[i] the child link
  /// of joint i (1..dof); X_WL[dof] is the flange.
  std::array<Eigen::Isometry3d, kMaxDof + 1> X_WL{};
  std::array<Eigen::Vector3d, kMaxDof> axis_W{};    ///< joint i's unit axis in W (0-based)
  std::array<Eigen::Vector3d, kMaxDof> origin_W{};  ///< a point on joint i's axis in W [m]
  Eigen::Isometry3d X_WF{Eigen::Isometry3d::Identity()};  ///< flange pose
  Eigen::Isometry3d X_WT{Eigen::Isometry3d::Identity()};  ///< TCP pose (X_WF * robot.X_FT)
};

/// Fills every frame of `data` for joint positions q (size dof(), rad).
/// No allocation, no throw; q is not checked against the limits.
void forward_kinematics(const RobotModel& robot, KinematicsData& data, const JointVector& q);

/// Which point the Jacobian's linear rows refer to.
enum class JacobianPoint { tcp, flange };

/// Geometric Jacobian (6 x dof) at the configuration of the last
/// forward_kinematics(): column i = [a_i x (p - o_i); a_i], all in W.
void jacobian(const RobotModel& robot, const KinematicsData& data, Jacobian& J,
              JacobianPoint point = JacobianPoint::tcp);

/// Yoshikawa's manipulability sqrt(det(J J^T)) of the full 6 x dof Jacobian.
double manipulability(const Jacobian& J);

/// Translational manipulability sqrt(det(Jv Jv^T)) of the 3 linear rows [m^3].
double translational_manipulability(const Jacobian& J);

/// Unit quaternion of a rotation with w >= 0 (the sign convention of every CSV file).
Eigen::Quaterniond canonical_quaternion(const Eigen::Matrix3d& R);

}  // namespace sfrida::sim
