#pragma once
/// A serial robot arm read from a URDF with urdfdom: its revolute joints from
/// the base to the flange, their origins, axes and limits, and the tool frame.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sfrida::sim {

struct BrushSpec;

/// Largest number of joints a chain may have (xArm7). Joint vectors and
/// Jacobians are fixed-capacity, so the hot paths never allocate.
inline constexpr int kMaxDof = 7;

/// Joint positions [rad], size dof() of the robot (capacity kMaxDof, stack storage).
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDof, 1>;
/// Geometric Jacobian, 6 x dof(): rows 0..2 linear velocity, rows 3..5 angular velocity, in W.
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxDof>;

/// One revolute joint of the chain, as the URDF gives it.
struct RobotJoint {
  std::string name;         ///< URDF joint name, e.g. "joint3"
  std::string parent_link;  ///< link the joint hangs on
  std::string child_link;   ///< link the joint moves (its frame is the joint frame)
  Eigen::Isometry3d X_PJ{Eigen::Isometry3d::Identity()};  ///< joint frame in the parent link frame at q = 0
  Eigen::Vector3d axis{Eigen::Vector3d::UnitZ()};          ///< unit rotation axis in the joint frame
  double lower{};     ///< position limit [rad]
  double upper{};     ///< position limit [rad]
  double velocity{};  ///< speed limit [rad/s]
  double effort{};    ///< torque limit [N m]
};

/// The kinematic chain base -> flange of one robot, plus the tool (TCP) frame.
/// Immutable during the algorithms; KinematicsData holds the scratch space.
struct RobotModel {
  std::string name;        ///< URDF robot name ("xarm7", "xarm6")
  std::string file;        ///< the URDF it came from (for messages)
  std::string base_link;   ///< root link; its frame is the world frame W
  std::string flange_link; ///< child link of the last joint ("link7"); the flange frame F
  std::vector<RobotJoint> joints;  ///< base to flange, dof() entries
  /// TCP (bristle tip) in the flange frame. Loading sets it from the URDF's
  /// fixed tool links when the TCP link exists, identity otherwise;
  /// attach_brush() replaces it with the brush spec's offset (the spec wins).
  Eigen::Isometry3d X_FT{Eigen::Isometry3d::Identity()};
  std::string tool_source;  ///< where X_FT came from: "urdf:<link>", "brush:<name>" or "none"

  int dof() const { return static_cast<int>(joints.size()); }
  JointVector lower_limits() const;     ///< [rad]
  JointVector upper_limits() const;     ///< [rad]
  JointVector velocity_limits() const;  ///< [rad/s]
  /// Joint names in chain order.
  std::vector<std::string> joint_names() const;
};

/// Reads `urdf_file` with urdfdom. The chain follows the revolute joints from
/// the root link to the last link that has a revolute child (fixed joints
/// inside the chain are folded into the next joint's origin). `tcp_link` names
/// the fixed tool link whose frame becomes X_FT ("" or a missing link: identity).
/// Throws InputError naming the file for a missing or unparsable file, a
/// branched chain, a joint type other than revolute/fixed in the chain, a
/// zero axis, missing limits, or more than kMaxDof joints.
RobotModel load_robot_model(const std::filesystem::path& urdf_file, std::string_view tcp_link = "brush_tip");

/// Replaces the tool frame by the brush's TCP: +z of the flange by
/// brush.tcp_offset() (ferrule + tuft length).
void attach_brush(RobotModel& robot, const BrushSpec& brush);

/// The models folder: $SFRIDA_MODELS_DIR when set, else the installed
/// share/sfrida/models beside the running executable's bin/ (`cmake
/// --install`), else `models/` next to the source tree found from the running
/// executable (../models, ../../models), else ./models, else the models/ of
/// the source tree it was built from.
/// Throws InputError when none holds xarm7.urdf.
std::filesystem::path find_models_dir();

/// models/<robot>.urdf for robot "xarm7" or "xarm6"; throws InputError(`--robot`) otherwise.
std::filesystem::path robot_urdf_path(const std::filesystem::path& models_dir, std::string_view robot);

/// True when every q[i] is finite and inside [lower, upper] of joint i (+ tol).
bool within_limits(const RobotModel& robot, const JointVector& q, double tol = 0.0);

}  // namespace sfrida::sim
