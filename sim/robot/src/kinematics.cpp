#include "sfrida/robot/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace sfrida::sim {
namespace {

// Rotation by angle q about the unit axis a (Rodrigues). The z axis, the only
// one the xArm files use, gets the short form.
inline Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& a, double q) {
  const double c = std::cos(q), s = std::sin(q);
  Eigen::Matrix3d R;
  if (a.x() == 0.0 && a.y() == 0.0 && a.z() == 1.0) {
    R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
    return R;
  }
  const double v = 1.0 - c;
  const double x = a.x(), y = a.y(), z = a.z();
  R << c + x * x * v, x * y * v - z * s, x * z * v + y * s,  //
      y * x * v + z * s, c + y * y * v, y * z * v - x * s,   //
      z * x * v - y * s, z * y * v + x * s, c + z * z * v;
  return R;
}

}  // namespace

KinematicsData::KinematicsData(const RobotModel& robot) : dof(robot.dof()) {
  X_WL.fill(Eigen::Isometry3d::Identity());
  axis_W.fill(Eigen::Vector3d::UnitZ());
  origin_W.fill(Eigen::Vector3d::Zero());
}

void forward_kinematics(const RobotModel& robot, KinematicsData& data, const JointVector& q) {
  const int n = robot.dof();
  data.dof = n;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  data.X_WL[0].setIdentity();
  for (int i = 0; i < n; ++i) {
    const RobotJoint& j = robot.joints[static_cast<std::size_t>(i)];
    // Joint frame at q = 0, then the rotation about the joint axis.
    p = p + R * j.X_PJ.translation();
    R = R * j.X_PJ.linear();
    data.origin_W[static_cast<std::size_t>(i)] = p;
    data.axis_W[static_cast<std::size_t>(i)] = R * j.axis;
    R = R * axis_rotation(j.axis, q[i]);
    auto& X = data.X_WL[static_cast<std::size_t>(i) + 1];
    X.linear() = R;
    X.translation() = p;
    X.makeAffine();
  }
  data.X_WF = data.X_WL[static_cast<std::size_t>(n)];
  data.X_WT.linear() = R * robot.X_FT.linear();
  data.X_WT.translation() = p + R * robot.X_FT.translation();
  data.X_WT.makeAffine();
}

void jacobian(const RobotModel& robot, const KinematicsData& data, Jacobian& J, JacobianPoint point) {
  const int n = robot.dof();
  J.resize(6, n);
  const Eigen::Vector3d p = point == JacobianPoint::tcp ? data.X_WT.translation() : data.X_WF.translation();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = data.axis_W[static_cast<std::size_t>(i)];
    J.col(i).head<3>() = a.cross(p - data.origin_W[static_cast<std::size_t>(i)]);
    J.col(i).tail<3>() = a;
  }
}

double manipulability(const Jacobian& J) {
  const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
  return std::sqrt(std::max(JJt.determinant(), 0.0));
}

double translational_manipulability(const Jacobian& J) {
  const Eigen::Matrix3d JJt = J.topRows<3>() * J.topRows<3>().transpose();
  return std::sqrt(std::max(JJt.determinant(), 0.0));
}

Eigen::Quaterniond canonical_quaternion(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

}  // namespace sfrida::sim
