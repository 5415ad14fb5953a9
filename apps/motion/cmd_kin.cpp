// sfrida kin fk|ik|reach: forward and inverse kinematics of the arm on CSV
// files, and the reachability check of a plan. Thin: parsing and printing only.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "common/cli_common.hpp"
#include "common/commands.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/csv.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/stroke/plan.hpp"
#include "sfrida/robot/brush_spec.hpp"
#include "sfrida/robot/ik.hpp"
#include "sfrida/robot/kinematics.hpp"
#include "sfrida/robot/reachability.hpp"
#include "sfrida/robot/robot_model.hpp"
#include "sfrida/robot/scene_layout.hpp"

namespace sfrida::app {
namespace {

using sim::JointVector;

struct KinOptions {
  std::string robot{"xarm7"};
  std::string urdf;    // overrides models/<robot>.urdf
  std::string models;  // overrides the models folder
  std::string in, out;
  std::string seed_joints;
  int restarts{20};
  bool allow_failures{false};  // ik: exit 0 even when some poses did not converge
  std::string plan, brush, scene;
  bool quiet{false}, json{false};
};

std::filesystem::path models_dir(const KinOptions& o) {
  return o.models.empty() ? sim::find_models_dir() : std::filesystem::path(o.models);
}

sim::RobotModel load_robot(const KinOptions& o) {
  const auto urdf = o.urdf.empty() ? sim::robot_urdf_path(models_dir(o), o.robot) : std::filesystem::path(o.urdf);
  return sim::load_robot_model(urdf);
}

const std::vector<std::string> kPoseHeader{"x", "y", "z", "qw", "qx", "qy", "qz"};

// How far from 1 the norm of an input quaternion may be.
constexpr double kUnitQuaternionTolerance = 1e-6;

/// A CSV file of numbers under `header`, with at least one row; every cell
/// is checked here, before any row is used.
CsvTable read_numeric_csv(const std::string& file, const std::vector<std::string>& header) {
  CsvTable t = read_csv(file, header);
  if (t.rows.empty()) throw InputError(file, "", "no data rows after the header");
  for (const CsvRow& row : t.rows)
    for (std::size_t c = 0; c < header.size(); ++c) (void)t.number(row, c);
  return t;
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::vector<std::string> joint_header(const sim::RobotModel& robot) {
  std::vector<std::string> h;
  for (int i = 0; i < robot.dof(); ++i) h.push_back("q" + std::to_string(i + 1));
  return h;
}

void check_limits(const sim::RobotModel& robot, const JointVector& q, const std::string& file, int line) {
  for (int i = 0; i < robot.dof(); ++i) {
    const auto& j = robot.joints[static_cast<std::size_t>(i)];
    if (q[i] < j.lower || q[i] > j.upper)
      throw InputError(file, "line " + std::to_string(line) + ": q" + std::to_string(i + 1) + " = " + num(q[i]),
                       "outside the limits [" + num(j.lower) + ", " + num(j.upper) + "] rad of " + j.name);
  }
}

void run_fk(const KinOptions& o) {
  const sim::RobotModel robot = load_robot(o);
  const CsvTable table = read_numeric_csv(o.in, joint_header(robot));
  sim::KinematicsData data(robot);
  CsvWriter out(kPoseHeader);
  for (const CsvRow& row : table.rows) {
    JointVector q(robot.dof());
    for (int i = 0; i < robot.dof(); ++i) q[i] = table.number(row, static_cast<std::size_t>(i));
    check_limits(robot, q, o.in, row.line);
    sim::forward_kinematics(robot, data, q);
    const Eigen::Vector3d p = data.X_WF.translation();
    const Eigen::Quaterniond qu = sim::canonical_quaternion(data.X_WF.linear());
    out.row({num(p.x()), num(p.y()), num(p.z()), num(qu.w()), num(qu.x()), num(qu.y()), num(qu.z())});
  }
  write_file_atomic(o.out, out.text());
}

JointVector parse_seed(const KinOptions& o, const sim::RobotModel& robot) {
  JointVector q(robot.dof());
  if (o.seed_joints.empty()) {
    const auto scene = sim::read_scene_layout(o.scene.empty() ? models_dir(o) / "scene.json" : std::filesystem::path(o.scene));
    const auto& home = scene.home_of(robot.name);
    if (static_cast<int>(home.size()) != robot.dof())
      throw InputError("scene", "home." + robot.name, "has " + std::to_string(home.size()) + " joints, expected " +
                                                         std::to_string(robot.dof()));
    for (int i = 0; i < robot.dof(); ++i) q[i] = home[static_cast<std::size_t>(i)];
    return q;
  }
  const auto cells = split_csv_line(o.seed_joints);
  if (static_cast<int>(cells.size()) != robot.dof())
    throw InputError("", "--seed-joints = " + o.seed_joints,
                     "has " + std::to_string(cells.size()) + " values, expected " + std::to_string(robot.dof()));
  for (int i = 0; i < robot.dof(); ++i) {
    const auto v = parse_finite_number(cells[static_cast<std::size_t>(i)]);
    if (!v)
      throw InputError("", "--seed-joints = " + o.seed_joints, "value " + std::to_string(i + 1) + " is not a finite number");
    q[i] = *v;
  }
  if (!sim::within_limits(robot, q))
    throw InputError("", "--seed-joints = " + o.seed_joints, "outside the joint limits of " + robot.name);
  return q;
}

void run_ik(const KinOptions& o) {
  sim::RobotModel robot = load_robot(o);
  robot.X_FT.setIdentity();  // the poses are flange poses, as `kin fk` writes them
  const CsvTable table = read_numeric_csv(o.in, kPoseHeader);
  const JointVector seed = parse_seed(o, robot);
  sim::IkOptions opt;
  opt.restarts = o.restarts;
  sim::IkSolver ik(robot, opt);
  ik.set_rest(seed);
  std::vector<std::string> header = joint_header(robot);
  header.push_back("status");
  CsvWriter out(header);
  JointVector path_seed = seed;
  int failed = 0;
  for (const CsvRow& row : table.rows) {
    std::vector<double> v(kPoseHeader.size());
    for (std::size_t c = 0; c < v.size(); ++c) v[c] = table.number(row, c);
    Eigen::Quaterniond qu(v[3], v[4], v[5], v[6]);
    const double norm = qu.norm();
    if (std::abs(norm - 1.0) > kUnitQuaternionTolerance)
      table.fail(row, "quaternion (qw, qx, qy, qz) has norm " + num(norm) + ", must be 1 (within 1e-6)");
    qu.normalize();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = qu.toRotationMatrix();
    X.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    // Rows are solved as a path: each from the previous solution.
    const sim::IkResult res = ik.solve(X, path_seed);
    if (res.ok()) path_seed = res.q;
    else ++failed;
    std::vector<std::string> cells;
    for (int i = 0; i < robot.dof(); ++i) cells.push_back(num(res.q[i]));
    cells.emplace_back(res.ok() ? "ok" : "not_converged");
    out.row(cells);
  }
  write_file_atomic(o.out, out.text());
  if (failed == 0) return;
  const std::string what = std::to_string(failed) + " of " + std::to_string(table.rows.size()) +
                           " poses did not converge (status not_converged in " + o.out + ")";
  // The table is written either way; without --allow-failures a miss is a failure of the run.
  if (!o.allow_failures) throw RuntimeFailure("kin ik: " + what);
  if (!o.quiet) std::cerr << "sfrida: kin ik: " << what << "\n";
}

void run_reach(const KinOptions& o) {
  const planner::Plan plan = planner::read_plan(o.plan);
  sim::RobotModel robot = load_robot(o);
  const auto dir = models_dir(o);
  // --brush is a spec file, as on every command; a bare name (the old
  // spelling) is still read from MODELS/brushes/.
  const bool name_only = !o.brush.empty() && !std::filesystem::exists(o.brush) && o.brush.find('/') == std::string::npos &&
                         !o.brush.ends_with(".json");
  const sim::BrushSpec brush = o.brush.empty() ? sim::load_brush(dir, plan.brush)
                               : name_only    ? sim::load_brush(dir, o.brush)
                                              : sim::read_brush_spec(o.brush);
  sim::attach_brush(robot, brush);
  const auto scene = sim::read_scene_layout(o.scene.empty() ? dir / "scene.json" : std::filesystem::path(o.scene));
  const auto rep = sim::require_plan_reachable(plan, o.plan, robot, brush, scene);
  if (o.json) {
    print_json({{"reachable", true},
                {"strokes", rep.strokes_checked},
                {"brush_points", rep.points_checked},
                {"robot", robot.name},
                {"brush", brush.name},
                {"min_manipulability", rep.min_manipulability},
                {"min_joint_limit_margin_rad", rep.min_limit_margin}});
    return;
  }
  if (o.quiet) return;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "reachable: %d strokes, %d brush points, robot %s, brush %s; min manipulability %.4g, min joint-limit "
                "margin %.3f rad\n",
                rep.strokes_checked, rep.points_checked, robot.name.c_str(), brush.name.c_str(),
                rep.min_manipulability, rep.min_limit_margin);
  std::cout << buf;
}

void add_common(CLI::App* c, KinOptions& o) {
  add_robot_option(c, o.robot);
  c->add_option("--urdf", o.urdf, "URDF file (default: models/<robot>.urdf)");
  add_models_option(c, o.models);
  add_quiet_flag(c, o.quiet);
}

}  // namespace

void add_kin_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("kin", "Robot kinematics: forward, inverse, reachability of a plan");
  cmd->require_subcommand(1);
  auto o = std::make_shared<KinOptions>();

  auto* fk = cmd->add_subcommand("fk", "Flange poses of joint configurations (CSV q1..qN -> x,y,z,qw,qx,qy,qz)");
  add_common(fk, *o);
  fk->add_option("--joints-file", o->in, "CSV with header q1,...,qN, one configuration a row [rad]")->required();
  fk->add_option("--out", o->out, "CSV x,y,z,qw,qx,qy,qz: flange pose in the base frame [m], qw >= 0")->required();
  fk->callback([o] { run_fk(*o); });

  auto* ik = cmd->add_subcommand("ik", "Joint configurations of flange poses (CSV x,y,z,qw,qx,qy,qz -> q1..qN,status)");
  add_common(ik, *o);
  ik->add_option("--poses-file", o->in, "CSV with header x,y,z,qw,qx,qy,qz (flange poses in the base frame)")->required();
  ik->add_option("--out", o->out, "CSV q1,...,qN,status (status ok or not_converged)")->required();
  ik->add_option("--seed-joints", o->seed_joints,
                 "comma-separated seed of the first row [rad] (default: the scene's home); later rows start from the "
                 "previous solution");
  ik->add_option("--restarts", o->restarts, "random restarts for a pose the seed misses")->capture_default_str()
      ->check(CLI::Range(0, 1000));
  add_scene_option(ik, o->scene)->description("scene layout for the home seed (default: MODELS/scene.json)");
  ik->add_flag("--allow-failures", o->allow_failures,
               "exit 0 even when some poses did not converge (default: exit 1; the table is written either way)");
  ik->callback([o] { run_ik(*o); });

  auto* reach = cmd->add_subcommand("reach", "Check that every stroke of a plan is reachable with the brush normal to the canvas");
  add_common(reach, *o);
  reach->add_option("--plan", o->plan, "plan.json")->required();
  reach->add_option("--brush", o->brush, "brush spec file (sfrida.brush v1; default: MODELS/brushes/<plan brush>.json)");
  add_scene_option(reach, o->scene);
  add_json_flag(reach, o->json)->excludes("--quiet");
  reach->callback([o] { run_reach(*o); });
}

}  // namespace sfrida::app
