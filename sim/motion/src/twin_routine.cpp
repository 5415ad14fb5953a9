#include "sfrida/motion/twin_routine.hpp"

#include <algorithm>
#include <cmath>

#include "sfrida/core/error.hpp"
#include "sfrida/stroke/stroke.hpp"
#include "sfrida/robot/ik.hpp"

namespace sfrida::sim {
namespace {

double dist2(const Rgb& a, const Rgb& b) {
  return (a.r - b.r) * (a.r - b.r) + (a.g - b.g) * (a.g - b.g) + (a.b - b.b) * (a.b - b.b);
}

// Minimum-jerk time scaling s(u) in [0, 1].
double min_jerk(double u) { return u * u * u * (10.0 + u * (-15.0 + 6.0 * u)); }

struct PathBuilder {
  double dt;
  std::vector<Eigen::Vector3d> p;   // TCP positions in W
  std::vector<TwinSegment> segs;

  void begin(SegmentKind kind, int stroke, int well) {
    if (!segs.empty()) segs.back().end = p.size();
    segs.push_back({kind, stroke, well, p.size(), p.size()});
  }
  // Straight move with minimum-jerk timing.
  void move_to(const Eigen::Vector3d& target, double speed, double min_time) {
    const Eigen::Vector3d a = p.back();
    const double T = std::max(min_time, 1.875 * (target - a).norm() / speed);  // peak speed 1.875 x mean
    const int n = std::max(1, static_cast<int>(std::ceil(T / dt)));
    for (int i = 1; i <= n; ++i) p.push_back(a + (target - a) * min_jerk(static_cast<double>(i) / n));
  }
  void hold(double T) {
    const int n = static_cast<int>(std::ceil(T / dt));
    for (int i = 0; i < n; ++i) p.push_back(p.back());
  }
  void finish() {
    if (!segs.empty()) segs.back().end = p.size();
  }
};

}  // namespace

std::vector<Rgb> plan_well_colors(const Plan& plan, std::size_t wells) {
  if (!plan.palette.empty()) {
    std::vector<Rgb> c = plan.palette;
    if (c.size() > wells) c.resize(wells);
    return c;
  }
  std::vector<Rgb> c;
  for (const Stroke& s : plan.strokes)
    if (c.size() < wells && std::find(c.begin(), c.end(), s.color) == c.end()) c.push_back(s.color);
  return c;
}

int stroke_well(const Plan& plan, const std::vector<Rgb>& wells, std::size_t k) {
  const Stroke& s = plan.strokes[k];
  if (s.palette_index && *s.palette_index >= 0 && static_cast<std::size_t>(*s.palette_index) < wells.size())
    return *s.palette_index;
  int best = 0;
  for (std::size_t i = 1; i < wells.size(); ++i)
    if (dist2(wells[i], s.color) < dist2(wells[static_cast<std::size_t>(best)], s.color)) best = static_cast<int>(i);
  return best;
}

TwinTrajectory build_routine(const Plan& plan, const RobotModel& robot, const BrushSpec& brush,
                             const SceneLayout& layout, const std::vector<double>& home, const RoutineOptions& o) {
  const int dof = robot.dof();
  if (static_cast<int>(home.size()) != dof) throw InputError("scene", "home", "wrong number of joints");
  if (layout.palette.wells.empty()) throw InputError("scene", "palette.wells", "the scene has no paint wells");
  const std::vector<Rgb> wells = plan_well_colors(plan, layout.palette.wells.size());
  const CanvasPose& cv = layout.canvas;
  KinematicsData kin(robot);
  JointVector q_home(dof);
  for (int j = 0; j < dof; ++j) q_home[j] = home[static_cast<std::size_t>(j)];
  forward_kinematics(robot, kin, q_home);

  PathBuilder b{o.sample_period, {kin.X_WT.translation()}, {}};
  const Eigen::Vector3d up(0, 0, 1);
  auto dip_at = [&](const Eigen::Vector3d& surface, double depth, SegmentKind kind, int stroke, int well, double wipe) {
    b.begin(kind, stroke, well);
    b.move_to(surface + up * o.hover, o.travel_speed, o.min_move_time);
    b.move_to(surface - up * depth, 0.5 * o.travel_speed, o.min_move_time);
    if (wipe > 0) {
      b.move_to(surface - up * depth + Eigen::Vector3d(wipe, 0, 0), 0.1, o.min_move_time);
    } else {
      b.hold(o.dwell);
    }
    b.move_to(b.p.back() + up * (depth + o.hover), 0.5 * o.travel_speed, o.min_move_time);
  };
  int current_well = -1, since_reload = 0, since_clean = 0;
  for (std::size_t k = 0; k < plan.strokes.size(); ++k) {
    const Stroke& s = plan.strokes[k];
    const int well = stroke_well(plan, wells, k);
    const int sk = static_cast<int>(k);
    const bool change = current_well >= 0 && well != current_well;
    if (change || (since_clean >= o.clean_every && current_well >= 0)) {
      dip_at(layout.water.position, o.water_depth, SegmentKind::water, sk, -1, 0.0);
      dip_at(layout.rag.position, o.rag_depth, SegmentKind::rag, sk, -1, 0.02);
      since_clean = 0;
    }
    if (current_well != well || since_reload >= o.reload_every) {
      dip_at(layout.palette.wells[static_cast<std::size_t>(well)], o.dip_depth, SegmentKind::dip, sk, well, 0.0);
      since_reload = 0;
      current_well = well;
    }
    // Travel to hover over the start, approach, then the stroke itself.
    const Eigen::Vector2d start = centerline_point(s, 0.0);
    b.begin(SegmentKind::travel, sk, -1);
    b.move_to(cv.to_world({start.x(), start.y(), o.hover}), o.travel_speed, o.min_move_time);
    b.move_to(cv.to_world({start.x(), start.y(), o.approach}), 0.5 * o.travel_speed, o.min_move_time);
    b.begin(SegmentKind::stroke, sk, well);
    // Down to the first press depth, along the curve, and up: the press
    // profile (0.2, z, z, 0.2) maps to tip heights -depth * press_range; the
    // tip leads the bristles' contact patch against their drag (DragLead).
    b.move_to(cv.to_world({start.x(), start.y(), brush.tip_height(press_depth_at(s.z, 0.0))}), 0.05, 0.12);
    const std::vector<Eigen::Vector3d> tip = drag_led_paint_points(s, brush, o.drag, 0.0005);
    std::vector<double> along(tip.size(), 0.0);
    for (std::size_t i = 1; i < tip.size(); ++i) along[i] = along[i - 1] + (tip[i] - tip[i - 1]).norm();
    const double L = std::max(along.back(), 1e-4);
    const double T = L / o.stroke_speed;
    const int n = std::max(2, static_cast<int>(std::ceil(T / o.sample_period)));
    std::size_t seg_i = 1;
    for (int i = 1; i <= n; ++i) {
      // Minimum-jerk timing along the tip's polyline.
      const double u = min_jerk(static_cast<double>(i) / n) * along.back();
      while (seg_i + 1 < tip.size() && along[seg_i] < u) ++seg_i;
      const double len = along[seg_i] - along[seg_i - 1];
      const double a = len > 0.0 ? std::clamp((u - along[seg_i - 1]) / len, 0.0, 1.0) : 1.0;
      b.p.push_back(cv.to_world(tip[seg_i - 1] + a * (tip[seg_i] - tip[seg_i - 1])));
    }
    b.begin(SegmentKind::travel, sk, -1);
    b.move_to(b.p.back() + cv.normal_W() * (o.lift + brush.press_range), 0.5 * o.travel_speed, o.min_move_time);
    ++since_reload;
    ++since_clean;
  }
  b.begin(SegmentKind::travel, -1, -1);
  b.move_to(kin.X_WT.translation(), o.travel_speed, o.min_move_time);
  b.finish();

  // IK at every sample, seeded by the previous solution (smooth joint paths).
  TwinTrajectory traj;
  traj.dt = o.sample_period;
  traj.dof = dof;
  const std::size_t n = b.p.size();
  traj.q.resize(n * dof);
  IkSolver ik(robot);
  ik.set_rest(q_home);
  JointVector q = q_home;
  const Eigen::Vector3d axis = -cv.normal_W();
  std::size_t seg = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (seg + 1 < b.segs.size() && i >= b.segs[seg].end) ++seg;
    const IkResult r = ik.solve_axis(b.p[i], axis, q);
    if (!r.ok() || r.position_error > 1e-4) {
      const int stroke = b.segs[seg].stroke;
      throw InputError("plan", stroke >= 0 ? "strokes[" + std::to_string(stroke) + "]" : "home",
                       std::string("unreachable: the brush cannot reach (") + format_number(b.p[i].x()) + ", " +
                           format_number(b.p[i].y()) + ", " + format_number(b.p[i].z()) + ") m in the " +
                           std::string(to_word(b.segs[seg].kind)) + " (IK error " + format_number(r.position_error) + " m)");
    }
    q = r.q;
    for (int j = 0; j < dof; ++j) traj.q[i * dof + j] = q[j];
  }
  // Velocities and accelerations by central differences.
  traj.qd.assign(n * dof, 0.0);
  traj.qdd.assign(n * dof, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i)
    for (int j = 0; j < dof; ++j) {
      const double a = traj.q[(i - 1) * dof + j], c = traj.q[i * dof + j], e = traj.q[(i + 1) * dof + j];
      traj.qd[i * dof + j] = (e - a) / (2 * o.sample_period);
      // Feed-forward only: bounded so that corners of the path do not kick the arm.
      traj.qdd[i * dof + j] = std::clamp((e - 2 * c + a) / (o.sample_period * o.sample_period), -20.0, 20.0);
    }
  traj.segments = b.segs;
  return traj;
}

}  // namespace sfrida::sim
