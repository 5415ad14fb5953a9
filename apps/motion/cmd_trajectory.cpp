// sfrida trajectory --plan plan.json --out traj.json [--csv joints.csv] [--robot xarm7|xarm6]
//                   [--rate HZ] [--limits-urdf FILE] [--brush FILE] [--models DIR] [--scene FILE]
//                   [--quiet | --json]: the painting
// routine of a plan as a sampled joint trajectory (`sfrida.trajectory` v1), checked
// against a URDF's joint limits, and its joint positions as CSV for a real xArm
// (docs/trajectory.md#export-for-a-real-xarm).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "common/cli_common.hpp"
#include "common/commands.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/stroke/plan.hpp"
#include "sfrida/motion/trajectory_export.hpp"
#include "sfrida/motion/trajectory_file.hpp"
#include "sfrida/robot/brush_spec.hpp"
#include "sfrida/motion/painting_routine.hpp"
#include "sfrida/robot/robot_model.hpp"
#include "sfrida/robot/scene_layout.hpp"

namespace sfrida::app {
namespace {

struct TrajectoryArgs {
  std::string plan, out, csv, robot{"xarm7"}, brush, models, scene, limits_urdf;
  bool quiet{false}, json{false};
  double rate{sim::XarmServoLimits::max_rate_hz};
  sim::PaintingRoutineOptions options{};
};

std::string fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

// Every sample within the URDF's joint limits, else exit 2 naming the joint and the time.
void check_limits(const sim::TrajectoryFile& file, const sim::RobotModel& limits) {
  const auto v = sim::find_joint_limit_violation(file, limits);
  if (!v) return;
  const bool position = v->quantity == "position";
  const std::string unit = position ? " rad" : " rad/s";
  throw InputError(limits.file, v->joint + " at t = " + fixed(v->t, 3) + " s",
                   v->quantity + " " + format_number(v->value) + unit + " is outside the URDF's limits [" +
                       format_number(v->lower) + ", " + format_number(v->upper) + "]" + unit);
}

// The CSV goes to a real xArm's servo mode: within its rate and step (docs/trajectory.md#export-for-a-real-xarm).
void check_servo_limits(const TrajectoryArgs& a, const sim::TrajectoryFile& file) {
  using X = sim::XarmServoLimits;
  if (a.rate > X::max_rate_hz)
    throw InputError("sfrida trajectory", "--rate = " + format_number(a.rate),
                     "--csv is for the xArm controller, which takes at most 250 Hz (commands above are dropped)");
  const sim::TcpStep step = sim::largest_tcp_step(file);
  if (step.distance > X::max_step_m)
    throw InputError("sfrida trajectory", "--rate = " + format_number(a.rate),
                     "the TCP moves " + fixed(step.distance * 1e3, 2) + " mm between two samples at t = " +
                         fixed(step.t, 3) + " s; the xArm's servo mode takes at most 10 mm: raise --rate");
}

void run(const TrajectoryArgs& a) {
  const planner::Plan plan = planner::read_plan(a.plan);
  const auto models = a.models.empty() ? sim::find_models_dir() : std::filesystem::path(a.models);
  sim::RobotModel robot = sim::load_robot_model(sim::robot_urdf_path(models, a.robot));
  const sim::RobotModel limits = a.limits_urdf.empty() ? robot : sim::load_robot_model(a.limits_urdf);
  const sim::BrushSpec brush = a.brush.empty() ? sim::load_brush(models, plan.brush) : sim::read_brush_spec(a.brush);
  sim::attach_brush(robot, brush);
  const std::filesystem::path scene_path = a.scene.empty() ? models / "scene.json" : std::filesystem::path(a.scene);
  const sim::SceneLayout scene = sim::read_scene_layout(scene_path);
  const std::vector<double>& home_v = scene.home_of(a.robot);
  if (static_cast<int>(home_v.size()) != robot.dof())
    throw InputError(scene_path.string(), "home." + a.robot, "needs " + std::to_string(robot.dof()) + " joint values");
  sim::JointVector home(robot.dof());
  for (int j = 0; j < robot.dof(); ++j) home[j] = home_v[j];
  const sim::PaintingRoutine routine = sim::build_painting_routine(plan, robot, scene, brush, home, a.options);
  sim::TrajectoryFile file = sim::sample_trajectory(routine.trajectory, robot, a.rate);
  file.plan = a.plan;
  file.strokes = routine.strokes;
  file.dips = routine.dips;
  file.cleanings = routine.cleanings;
  // Checked before anything is written: a motion the arm cannot make leaves no file.
  check_limits(file, limits);
  if (!a.csv.empty()) check_servo_limits(a, file);
  sim::write_trajectory(a.out, file);
  if (!a.csv.empty()) write_file_atomic(a.csv, sim::joint_positions_csv(file));
  const double peak_ratio = sim::peak_velocity_ratio(file, limits);
  const double max_step_mm = sim::largest_tcp_step(file).distance * 1e3;
  if (a.json) {
    print_json({{"duration_s", routine.trajectory.duration()},
                {"strokes", routine.strokes},
                {"dips", routine.dips},
                {"cleanings", routine.cleanings},
                {"samples", file.samples.size()},
                {"peak_velocity_ratio", peak_ratio},
                {"max_tcp_step_mm", max_step_mm}});
    return;
  }
  if (a.quiet) return;
  std::printf("duration_s %.3f\n", routine.trajectory.duration());
  std::printf("strokes %d\n", routine.strokes);
  std::printf("dips %d\n", routine.dips);
  std::printf("cleanings %d\n", routine.cleanings);
  std::printf("samples %zu\n", file.samples.size());
  std::printf("peak_velocity_ratio %.4f\n", peak_ratio);
  std::printf("max_tcp_step_mm %.3f\n", max_step_mm);
}

}  // namespace

void add_trajectory_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "trajectory",
      "Turn a plan into the painting routine's joint trajectory (sfrida.trajectory), sampled at --rate\n"
      "(default 250 Hz, the xArm controller's rate), every sample checked against the URDF's joint\n"
      "position and velocity limits (exit 2 naming the joint and the time); --csv FILE also writes the\n"
      "joint positions for a real xArm's servo mode (docs/trajectory.md#export-for-a-real-xarm).");
  auto a = std::make_shared<TrajectoryArgs>();
  cmd->add_option("--plan", a->plan, "plan.json (sfrida.plan)")->required();
  cmd->add_option("--out", a->out, "output trajectory file (sfrida.trajectory v1)")->required();
  cmd->add_option("--csv", a->csv, "also write the joint positions as CSV (t_s,joint1_rad,...; at most 250 Hz)");
  add_robot_option(cmd, a->robot);
  cmd->add_option("--rate", a->rate, "samples per second [Hz]")->check(CLI::Range(1.0, 10000.0))->capture_default_str();
  cmd->add_option("--limits-urdf", a->limits_urdf,
                  "URDF whose joint limits every sample must hold, e.g. the real arm's (default: the robot model's)");
  cmd->add_option("--brush", a->brush, "brush spec file (default models/brushes/<plan brush>.json)");
  add_models_option(cmd, a->models);
  add_scene_option(cmd, a->scene);
  cmd->add_option("--dip-every", a->options.dip_every, "reload paint every N strokes")
      ->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_option("--clean-every", a->options.clean_every, "water and rag every N strokes")
      ->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_option("--brush-speed", a->options.max_brush_speed, "largest TCP speed in contact [m/s]")
      ->check(CLI::Range(1e-4, 1.0))->capture_default_str();
  add_quiet_flag(cmd, a->quiet);
  add_json_flag(cmd, a->json)->excludes("--quiet");
  cmd->callback([a] { run(*a); });
}

}  // namespace sfrida::app
