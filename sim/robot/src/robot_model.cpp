#include "sfrida/robot/robot_model.hpp"

#include <cmath>
#include <cstdlib>
#include <exception>
#include <functional>

#include <urdf_parser/urdf_parser.h>

#include "sfrida/core/error.hpp"
#include "sfrida/robot/brush_spec.hpp"

namespace sfrida::sim {
namespace {

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const auto& r = pose.rotation;
  X.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

bool movable(const urdf::Joint& j) { return j.type != urdf::Joint::FIXED; }

struct Reach {
  Eigen::Isometry3d X;  // accumulated fixed transforms from the start link to the joint's parent side
  urdf::JointConstSharedPtr joint;
};

}  // namespace

JointVector RobotModel::lower_limits() const {
  JointVector v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints[static_cast<std::size_t>(i)].lower;
  return v;
}
JointVector RobotModel::upper_limits() const {
  JointVector v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints[static_cast<std::size_t>(i)].upper;
  return v;
}
JointVector RobotModel::velocity_limits() const {
  JointVector v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints[static_cast<std::size_t>(i)].velocity;
  return v;
}
std::vector<std::string> RobotModel::joint_names() const {
  std::vector<std::string> names;
  for (const auto& j : joints) names.push_back(j.name);
  return names;
}

RobotModel load_robot_model(const std::filesystem::path& urdf_file, std::string_view tcp_link) {
  const std::string file = urdf_file.string();
  if (!std::filesystem::is_regular_file(urdf_file)) throw InputError(file, "", "URDF file not found");
  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = urdf::parseURDFFile(file);
  } catch (const std::exception& e) {
    throw InputError(file, "", std::string("not a valid URDF (") + e.what() + ")");
  }
  if (!urdf || !urdf->getRoot()) throw InputError(file, "", "not a valid URDF (urdfdom could not parse it)");

  RobotModel robot;
  robot.name = urdf->getName();
  robot.file = file;
  robot.base_link = urdf->getRoot()->name;

  // Walks links through fixed joints; collects the movable joints met first.
  std::function<void(const urdf::Link&, const Eigen::Isometry3d&, std::vector<Reach>&)> collect =
      [&](const urdf::Link& link, const Eigen::Isometry3d& X, std::vector<Reach>& out) {
        for (const auto& j : link.child_joints) {
          if (movable(*j)) {
            out.push_back({X, j});
          } else {
            const auto child = urdf->getLink(j->child_link_name);
            if (child) collect(*child, X * to_isometry(j->parent_to_joint_origin_transform), out);
          }
        }
      };

  urdf::LinkConstSharedPtr link = urdf->getRoot();
  for (;;) {
    std::vector<Reach> next;
    collect(*link, Eigen::Isometry3d::Identity(), next);
    if (next.empty()) break;
    if (next.size() > 1)
      throw InputError(file, "link " + link->name,
                       "the chain branches (joints " + next[0].joint->name + " and " + next[1].joint->name +
                           "); only serial arms are supported");
    const urdf::Joint& j = *next[0].joint;
    if (j.type != urdf::Joint::REVOLUTE)
      throw InputError(file, "joint " + j.name, "only revolute joints with limits are supported in the chain");
    if (!j.limits) throw InputError(file, "joint " + j.name, "missing <limit>");
    if (!(j.limits->lower < j.limits->upper))
      throw InputError(file, "joint " + j.name, "limit lower must be below upper");
    const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    if (!(axis.norm() > 1e-12)) throw InputError(file, "joint " + j.name, "zero axis");
    if (robot.dof() == kMaxDof)
      throw InputError(file, "joint " + j.name, "more than " + std::to_string(kMaxDof) + " joints in the chain");
    RobotJoint rj;
    rj.name = j.name;
    rj.parent_link = j.parent_link_name;
    rj.child_link = j.child_link_name;
    rj.X_PJ = next[0].X * to_isometry(j.parent_to_joint_origin_transform);
    rj.axis = axis.normalized();
    rj.lower = j.limits->lower;
    rj.upper = j.limits->upper;
    rj.velocity = j.limits->velocity;
    rj.effort = j.limits->effort;
    robot.joints.push_back(rj);
    link = urdf->getLink(j.child_link_name);
    if (!link) throw InputError(file, "joint " + j.name, "child link '" + j.child_link_name + "' does not exist");
  }
  if (robot.joints.empty()) throw InputError(file, "", "no revolute joint found from the root link " + robot.base_link);
  robot.flange_link = link->name;

  // The TCP: a link hanging on the flange through fixed joints only.
  robot.tool_source = "none";
  if (!tcp_link.empty()) {
    std::function<bool(const urdf::Link&, const Eigen::Isometry3d&)> find_tcp = [&](const urdf::Link& l,
                                                                                   const Eigen::Isometry3d& X) {
      if (l.name == tcp_link) {
        robot.X_FT = X;
        robot.tool_source = "urdf:" + l.name;
        return true;
      }
      for (const auto& j : l.child_joints) {
        if (movable(*j)) continue;
        const auto child = urdf->getLink(j->child_link_name);
        if (child && find_tcp(*child, X * to_isometry(j->parent_to_joint_origin_transform))) return true;
      }
      return false;
    };
    find_tcp(*link, Eigen::Isometry3d::Identity());
  }
  return robot;
}

void attach_brush(RobotModel& robot, const BrushSpec& brush) {
  robot.X_FT = brush.X_FT();
  robot.tool_source = "brush:" + brush.name;
}

std::filesystem::path find_models_dir() {
  namespace fs = std::filesystem;
  const auto holds = [](const fs::path& p) { return fs::is_regular_file(p / "xarm7.urdf"); };
  if (const char* env = std::getenv("SFRIDA_MODELS_DIR"); env && *env) {
    if (!holds(env)) throw InputError(env, "", "SFRIDA_MODELS_DIR does not hold xarm7.urdf");
    return env;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    // An installed program: PREFIX/bin/sfrida and PREFIX/share/sfrida/models (docs/cli.md#install).
    if (const fs::path installed = exe.parent_path() / SFRIDA_INSTALLED_MODELS_FROM_BIN; holds(installed))
      return installed.lexically_normal();
    fs::path dir = exe.parent_path();
    for (int up = 0; up < 5 && !dir.empty(); ++up, dir = dir.parent_path()) {
      if (holds(dir / "models")) return dir / "models";
      if (dir == dir.root_path()) break;
    }
  }
  if (holds("models")) return fs::absolute("models");
  // Last, the source tree this program was built from (an out-of-tree build).
  if (holds(SFRIDA_SOURCE_MODELS_DIR)) return SFRIDA_SOURCE_MODELS_DIR;
  throw InputError("models", "", "cannot find the models folder (set SFRIDA_MODELS_DIR)");
}

std::filesystem::path robot_urdf_path(const std::filesystem::path& models_dir, std::string_view robot) {
  if (robot != "xarm7" && robot != "xarm6")
    throw InputError("", "--robot = " + std::string(robot), "must be xarm7 or xarm6");
  return models_dir / (std::string(robot) + ".urdf");
}

bool within_limits(const RobotModel& robot, const JointVector& q, double tol) {
  if (q.size() != robot.dof()) return false;
  for (int i = 0; i < robot.dof(); ++i) {
    const auto& j = robot.joints[static_cast<std::size_t>(i)];
    if (!std::isfinite(q[i]) || q[i] < j.lower - tol || q[i] > j.upper + tol) return false;
  }
  return true;
}

}  // namespace sfrida::sim
