#include "sfrida/twin/scene_builder.hpp"

#include <cmath>
#include <numbers>
#include <map>
#include <sstream>

#include <urdf_parser/urdf_parser.h>

#include "sfrida/core/error.hpp"

namespace sfrida::sim {
namespace {

std::string num(double v) { return format_number(v); }
std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }
std::string quat(const Eigen::Quaterniond& q) {
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}
std::string rgb(const Rgb& c, double a = 1.0) { return num(c.r) + " " + num(c.g) + " " + num(c.b) + " " + num(a); }

Eigen::Isometry3d to_iso(const urdf::Pose& p) {
  double qx = 0, qy = 0, qz = 0, qw = 1;
  p.rotation.getQuaternion(qx, qy, qz, qw);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

// MuJoCo camera orientation: it looks along its -z with +x right, +y up.
std::string look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d x = f.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = x.cross(f);
  return vec(x) + " " + vec(y);
}

// Inertial and collision geoms of one URDF link, as MJCF lines.
void write_link_contents(std::ostringstream& x, const urdf::Link& link, const std::string& indent,
                         const std::string& file) {
  if (link.inertial) {
    const auto& in = *link.inertial;
    const Eigen::Isometry3d X = to_iso(in.origin);
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    // MJCF forbids quat together with fullinertia: express the tensor in the link frame.
    const Eigen::Matrix3d I_L = X.linear() * I * X.linear().transpose();
    x << indent << "<inertial pos=\"" << vec(X.translation()) << "\" mass=\"" << num(in.mass) << "\" fullinertia=\""
      << num(I_L(0, 0)) << " " << num(I_L(1, 1)) << " " << num(I_L(2, 2)) << " " << num(I_L(0, 1)) << " "
      << num(I_L(0, 2)) << " " << num(I_L(1, 2)) << "\"/>\n";
  }
  int n = 0;
  for (const auto& col : link.collision_array) {
    if (!col || !col->geometry) continue;
    const Eigen::Isometry3d X = to_iso(col->origin);
    const std::string name = link.name + "_geom" + std::to_string(n++);
    x << indent << "<geom name=\"" << name << "\" pos=\"" << vec(X.translation()) << "\" quat=\""
      << quat(Eigen::Quaterniond(X.linear())) << "\" ";
    // Arm geoms only detect contact (contype 2): touching the canvas or the table is an error.
    const std::string flags = "contype=\"2\" conaffinity=\"0\" group=\"1\" rgba=\"0.9 0.9 0.9 1\"";
    switch (col->geometry->type) {
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(*col->geometry);
        // Capsules collide analytically with boxes; cylinders need the convex solver.
        const double half = std::max(0.5 * c.length - c.radius, 1e-4);
        x << "type=\"capsule\" size=\"" << num(c.radius) << " " << num(half) << "\" " << flags << "/>\n";
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*col->geometry);
        x << "type=\"box\" size=\"" << num(0.5 * b.dim.x) << " " << num(0.5 * b.dim.y) << " " << num(0.5 * b.dim.z)
          << "\" " << flags << "/>\n";
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& s = static_cast<const urdf::Sphere&>(*col->geometry);
        x << "type=\"sphere\" size=\"" << num(s.radius) << "\" " << flags << "/>\n";
        break;
      }
      default:
        throw InputError(file, "link " + link.name, "collision meshes are not supported; use cylinders, boxes or spheres");
    }
  }
}

}  // namespace

std::string build_scene_xml(const RobotModel& robot, const BrushSpec& brush, const SceneLayout& layout,
                            const std::vector<Rgb>& well_colors, const std::vector<double>& home,
                            const SceneOptions& o) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(robot.file);
  if (!urdf) throw InputError(robot.file, "", "urdfdom could not parse the URDF");
  std::ostringstream x;
  x << "<mujoco model=\"sfrida_" << robot.name << "\">\n";
  x << "<compiler angle=\"radian\" autolimits=\"true\" boundmass=\"1e-7\" boundinertia=\"1e-13\"/>\n";
  x << "<option timestep=\"" << num(o.timestep) << "\" integrator=\"" << o.integrator << "\" iterations=\""
    << o.solver_iterations << "\" tolerance=\"1e-10\" cone=\"pyramidal\" solver=\"Newton\"/>\n";
  x << "<size nconmax=\"" << o.nconmax << "\" njmax=\"" << o.njmax << "\"/>\n";
  x << "<visual>\n  <global offwidth=\"" << o.offscreen_width << "\" offheight=\"" << o.offscreen_height
    << "\"/>\n  <quality shadowsize=\"0\" offsamples=\"" << o.multisamples << "\"/>\n"
    << "  <headlight ambient=\"0.45 0.45 0.45\" diffuse=\"0.5 0.5 0.5\" specular=\"0 0 0\"/>\n"
    << "  <map znear=\"0.01\" zfar=\"20\"/>\n</visual>\n";
  x << "<asset>\n  <texture name=\"" << SceneNames::paint_texture << "\" type=\"2d\" builtin=\"flat\" width=\""
    << o.texture_width << "\" height=\"" << o.texture_height << "\" rgb1=\"1 1 1\" rgb2=\"1 1 1\"/>\n"
    << "  <material name=\"canvas\" texture=\"" << SceneNames::paint_texture
    << "\" texrepeat=\"1 1\" texuniform=\"false\" specular=\"0\" shininess=\"0\" reflectance=\"0\"/>\n"
    << "  <material name=\"wood\" rgba=\"0.55 0.42 0.3 1\" specular=\"0.05\"/>\n";
  if (o.backdrop)
    x << "  <texture name=\"backdrop\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.86 0.87 0.89\" "
         "rgb2=\"0.6 0.61 0.63\" width=\"64\" height=\"384\"/>\n";
  x << "</asset>\n";
  x << "<worldbody>\n";
  x << "  <light name=\"sun\" directional=\"true\" pos=\"0 0 3\" dir=\"0 0 -1\" diffuse=\"0.35 0.35 0.35\" "
       "specular=\"0 0 0\" castshadow=\"false\"/>\n";
  // Cameras: an overview of robot and canvas for the video; a top camera
  // looking straight down on the canvas, image x along C's x, up along C's y.
  const CanvasPose& cv = layout.canvas;
  const Eigen::Vector3d c_W = cv.center_W();
  // The overview frames the arm, the canvas, the wells, the water and the rag
  // in the left two thirds of a 16:9 frame, the arm's highest point included,
  // keeping clear of the top-right corner where the top view is inset
  // (docs/twin.md#video: chosen by projecting those points).
  const Eigen::Vector3d eye = c_W + Eigen::Vector3d(0.38, -0.78, 1.15);
  const Eigen::Vector3d aim = c_W + Eigen::Vector3d(-0.10, 0.05, 0.195);
  x << "  <camera name=\"" << SceneNames::overview_camera << "\" pos=\"" << vec(eye) << "\" xyaxes=\""
    << look_at(eye, aim) << "\" fovy=\"35\"/>\n";
  const Eigen::Matrix3d R_WC = cv.X_WC().linear();
  const double fovy = 2.0 * std::atan(0.5 * cv.size.height * o.top_camera_margin / o.top_camera_height) * 180.0 / std::numbers::pi;
  x << "  <camera name=\"" << SceneNames::top_camera << "\" pos=\"" << vec(c_W + cv.normal_W() * o.top_camera_height)
    << "\" xyaxes=\"" << vec(R_WC.col(0)) << " " << vec(R_WC.col(1)) << "\" fovy=\"" << num(fovy) << "\"/>\n";
  // Table (the arm may not touch it: conaffinity 2), canvas (bristles and arm: 3).
  const Table& t = layout.table;
  if (o.backdrop)  // a floor 0.75 m below the table top, seen around it; no contacts
    x << "  <geom name=\"floor\" type=\"plane\" pos=\"" << num(t.center.x()) << " " << num(t.center.y()) << " "
      << num(t.top_z - 0.75) << "\" size=\"6 6 0.1\" rgba=\"0.7 0.7 0.7 1\" contype=\"0\" conaffinity=\"0\"/>\n";
  x << "  <geom name=\"" << SceneNames::table << "\" type=\"box\" pos=\"" << num(t.center.x()) << " " << num(t.center.y())
    << " " << num(t.top_z - 0.5 * t.thickness) << "\" size=\"" << num(0.5 * t.size.x()) << " " << num(0.5 * t.size.y())
    << " " << num(0.5 * t.thickness) << "\" material=\"wood\" contype=\"0\" conaffinity=\"2\"/>\n";
  const double canvas_thickness = std::max(cv.origin_W.z() - t.top_z, 0.002);
  const Eigen::Vector3d canvas_pos = c_W - cv.normal_W() * (0.5 * canvas_thickness);
  x << "  <geom name=\"" << SceneNames::canvas << "\" type=\"box\" pos=\"" << vec(canvas_pos) << "\" quat=\""
    << quat(Eigen::Quaterniond(R_WC)) << "\" size=\"" << num(0.5 * cv.size.width) << " " << num(0.5 * cv.size.height)
    << " " << num(0.5 * canvas_thickness) << "\" material=\"canvas\" contype=\"0\" conaffinity=\"3\" friction=\"" << num(o.tuft.friction)
    << " 0.005 0.0001\"/>\n";
  // Paint wells, water and rag: surfaces the bristles press on (conaffinity 1).
  const Palette& p = layout.palette;
  for (std::size_t i = 0; i < p.wells.size(); ++i) {
    const Rgb c = i < well_colors.size() ? well_colors[i] : Rgb{0.5, 0.5, 0.5};
    const Eigen::Vector3d pos = p.wells[i] - Eigen::Vector3d(0, 0, 0.5 * p.well_depth);
    x << "  <geom name=\"" << SceneNames::well(static_cast<int>(i)) << "\" type=\"cylinder\" pos=\"" << vec(pos)
      << "\" size=\"" << num(0.5 * p.well_diameter) << " " << num(0.5 * p.well_depth) << "\" rgba=\"" << rgb(c)
      << "\" contype=\"0\" conaffinity=\"1\"/>\n";
  }
  const WaterCup& w = layout.water;
  x << "  <geom name=\"" << SceneNames::water << "\" type=\"cylinder\" pos=\"" << vec(w.position - Eigen::Vector3d(0, 0, 0.5 * w.depth))
    << "\" size=\"" << num(0.5 * w.diameter) << " " << num(0.5 * w.depth)
    << "\" rgba=\"0.55 0.75 0.95 0.8\" contype=\"0\" conaffinity=\"1\"/>\n";
  const Rag& r = layout.rag;
  x << "  <geom name=\"" << SceneNames::rag << "\" type=\"box\" pos=\"" << vec(r.position - Eigen::Vector3d(0, 0, 0.003))
    << "\" size=\"" << num(0.5 * r.size.x()) << " " << num(0.5 * r.size.y())
    << " 0.003\" rgba=\"0.85 0.2 0.2 1\" contype=\"0\" conaffinity=\"1\"/>\n";

  // The arm: bodies are the URDF link frames (= joint frames), base welded to the world.
  const urdf::LinkConstSharedPtr base = urdf->getLink(robot.base_link);
  if (!base) throw InputError(robot.file, "link " + robot.base_link, "missing");
  x << "  <body name=\"" << robot.base_link << "\">\n";
  write_link_contents(x, *base, "    ", robot.file);
  std::string indent = "    ";
  for (const RobotJoint& j : robot.joints) {
    const urdf::LinkConstSharedPtr link = urdf->getLink(j.child_link);
    if (!link) throw InputError(robot.file, "link " + j.child_link, "missing");
    const urdf::JointConstSharedPtr uj = urdf->getJoint(j.name);
    const double friction = (uj && uj->dynamics && uj->dynamics->damping > 0) ? uj->dynamics->damping : o.arm_damping;
    // The servo's velocity gain is joint damping here, toward q̇ = 0, with
    // kv q̇_des added by its actuator: the same torque kv (q̇_des - q̇), but
    // MuJoCo's Euler integrator treats joint damping implicitly and an
    // actuator's velocity gain explicitly, which rings (kv h / I up to 2.4 at
    // the wrist joints, above explicit Euler's 2; docs/twin.md#control).
    const double damping = friction + o.kv_per_effort * j.effort;
    x << indent << "<body name=\"" << j.child_link << "\" pos=\"" << vec(j.X_PJ.translation()) << "\" quat=\""
      << quat(Eigen::Quaterniond(j.X_PJ.linear())) << "\">\n";
    x << indent << "  <joint name=\"" << j.name << "\" type=\"hinge\" axis=\"" << vec(j.axis) << "\" range=\""
      << num(j.lower) << " " << num(j.upper) << "\" damping=\"" << num(damping) << "\" armature=\"" << num(o.arm_armature)
      << "\"/>\n";
    write_link_contents(x, *link, indent + "  ", robot.file);
    indent += "  ";
  }
  // The brush hangs on the flange (its +z is the tool axis).
  std::istringstream brush_lines(brush_mjcf(brush, o.tuft));
  for (std::string line; std::getline(brush_lines, line);) x << indent << line << "\n";
  for (std::size_t i = 0; i <= robot.joints.size(); ++i) {
    indent.resize(indent.size() - 2);
    x << indent << "</body>\n";
  }
  x << "</worldbody>\n";
  // Position + velocity actuators per joint: with the joint damping, a PD
  // with velocity feed-forward (the velocity actuator gives kv q̇_des, the
  // damping -kv q̇); gravity and inertia feed-forward go to qfrc_applied.
  // kv q̇_des alone has no force range: only its sum with the damping is a
  // servo's torque, and the twin holds the whole sum within the effort.
  x << "<actuator>\n";
  for (const RobotJoint& j : robot.joints) {
    x << "  <position name=\"" << SceneNames::position_actuator(j.name) << "\" joint=\"" << j.name << "\" kp=\""
      << num(o.kp_per_effort * j.effort) << "\" ctrlrange=\"" << num(j.lower) << " " << num(j.upper)
      << "\" forcerange=\"" << num(-j.effort) << " " << num(j.effort) << "\"/>\n";
    x << "  <general name=\"" << SceneNames::velocity_actuator(j.name) << "\" joint=\"" << j.name << "\" gainprm=\""
      << num(o.kv_per_effort * j.effort) << "\" biasprm=\"0 0 0\"/>\n";
  }
  x << "</actuator>\n";
  if (!home.empty()) {
    // qpos: the arm joints first (they come first in the tree), bristles at rest.
    x << "<keyframe>\n  <key name=\"home\" qpos=\"";
    for (std::size_t i = 0; i < home.size(); ++i) x << (i ? " " : "") << num(home[i]);
    const int nb = brush.bristle_count * brush.segments_per_bristle * 2;
    for (int i = 0; i < nb; ++i) x << " 0";
    x << "\"/>\n</keyframe>\n";
  }
  x << "</mujoco>\n";
  return x.str();
}

}  // namespace sfrida::sim
