// The painting routine on a 20-stroke plan: joint limits everywhere (sampled),
// the brush above the canvas plane outside strokes, the TCP on each stroke's
// drag-led path, the dip and cleaning schedule, the labels, the trajectory file;
// the drag-led path itself (the contact patch follows the centreline); the
// well choice; the min-jerk motion of the same routine.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "sfrida/core/error.hpp"
#include "sfrida/core/json_io.hpp"
#include "sfrida/stroke/stroke.hpp"
#include "sfrida/motion/trajectory_file.hpp"
#include "sfrida/robot/brush_spec.hpp"
#include "sfrida/robot/ik.hpp"
#include "sfrida/robot/kinematics.hpp"
#include "sfrida/motion/joint_trajectory.hpp"
#include "sfrida/motion/painting_routine.hpp"
#include "sfrida/robot/robot_model.hpp"
#include "sfrida/robot/scene_layout.hpp"

namespace sfrida::sim {
namespace {

const std::filesystem::path kModels = std::filesystem::path(SFRIDA_SOURCE_DIR) / "models";

struct RoutineSetup {
  RobotModel robot;
  BrushSpec brush;
  SceneLayout scene;
  JointVector home;
};

/// The committed scene when it exists, else the layout's defaults with a row of wells.
RoutineSetup make_setup() {
  RoutineSetup s;
  s.robot = load_robot_model(kModels / "xarm7.urdf");
  s.brush = load_brush(kModels, "round_8mm");
  attach_brush(s.robot, s.brush);
  if (std::filesystem::exists(kModels / "scene.json")) s.scene = read_scene_layout(kModels / "scene.json");
  if (s.scene.palette.wells.empty())
    for (int i = 0; i < 6; ++i) s.scene.palette.wells.emplace_back(0.27 + 0.03 * i, -0.20, 0.015);
  if (s.scene.home.count("xarm7")) {
    const auto& h = s.scene.home_of("xarm7");
    s.home.resize(s.robot.dof());
    for (int j = 0; j < s.robot.dof(); ++j) s.home[j] = h[j];
  } else {
    IkSolver ik(s.robot);
    JointVector seed = JointVector::Zero(s.robot.dof());
    s.home = ik.solve_axis(s.scene.canvas.center_W() + Eigen::Vector3d(0, 0, 0.15), -s.scene.canvas.normal_W(), seed).q;
  }
  return s;
}

planner::Plan make_plan(int n) {
  planner::Plan plan;
  plan.palette = {{0.8, 0.1, 0.1}, {0.1, 0.2, 0.8}, {0.9, 0.8, 0.1}};
  std::mt19937_64 rng(5);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  for (int k = 0; k < n; ++k) {
    planner::Stroke s;
    s.length = u(0.01, 0.06);
    s.angle = u(-3.1, 3.1);
    s.bend = u(-0.5, 0.5) * std::min(s.length, 0.03);
    s.z = u(0.2, 0.9);
    // Keep the whole stroke on the canvas.
    s.x = u(0.07, plan.canvas.width - 0.07);
    s.y = u(0.07, plan.canvas.height - 0.07);
    s.palette_index = k < 9 ? 0 : (k < 15 ? 1 : 2);  // two color changes
    s.color = plan.palette[*s.palette_index];
    plan.strokes.push_back(s);
  }
  return plan;
}

TEST(PaintingRoutine, TwentyStrokesWithinLimitsAboveTheCanvasOnTheCentreline) {
  const RoutineSetup st = make_setup();
  const planner::Plan plan = make_plan(20);
  const PaintingRoutineOptions opt;
  const PaintingRoutine r = build_painting_routine(plan, st.robot, st.scene, st.brush, st.home, opt);
  EXPECT_EQ(r.strokes, 20);
  // FRIDA's schedule, counted independently: dip at 0, 4, 8, a color change at 9
  // (clean + dip), 12 (since the cleaning at 9: no, 13 is 4 after?) -- the rule:
  // dip when k % 4 == 0 or on a cleaning; clean on a color change or 12 strokes after the last cleaning.
  int dips = 0, cleanings = 0, since_clean = 0, prev = -1;
  for (int k = 0; k < 20; ++k) {
    const int w = *plan.strokes[k].palette_index;
    const bool clean = (prev >= 0 && w != prev) || since_clean >= opt.clean_every;
    if (clean) {
      ++cleanings;
      since_clean = 0;
    }
    if (k == 0 || clean || k % opt.dip_every == 0) ++dips;
    ++since_clean;
    prev = w;
  }
  EXPECT_EQ(r.dips, dips);
  EXPECT_EQ(r.cleanings, cleanings);
  EXPECT_EQ(cleanings, 2);

  const JointTrajectory& tr = r.trajectory;
  const int n = st.robot.dof();
  const JointVector lo = st.robot.lower_limits(), hi = st.robot.upper_limits(), vmax = st.robot.velocity_limits();
  KinematicsData kin(st.robot);
  Eigen::VectorXd q, qd, qdd, qdd_prev;
  JointVector qv(n);
  const double dt = 1e-3;
  double worst_v = 0, worst_a = 0, worst_j = 0, lowest_outside = 1.0, lowest_plane = 1.0;
  const CanvasSize& cs = st.scene.canvas.size;
  for (long i = 0;; ++i) {
    const double t = i * dt;
    if (t > tr.duration()) break;
    const std::size_t piece = tr.at_time(t, q, qd, qdd);
    for (int j = 0; j < n; ++j) {
      ASSERT_GE(q[j], lo[j] - 1e-9) << "joint " << j << " t=" << t;
      ASSERT_LE(q[j], hi[j] + 1e-9) << "joint " << j << " t=" << t;
      worst_v = std::max(worst_v, std::abs(qd[j]) / (vmax[j] * opt.velocity_scale));
      worst_a = std::max(worst_a, std::abs(qdd[j]) / opt.joint_acceleration);
      if (i > 0) worst_j = std::max(worst_j, std::abs(qdd[j] - qdd_prev[j]) / dt / opt.joint_jerk);
    }
    qdd_prev = qdd;
    if (!tr.pieces()[piece].contact) {
      for (int j = 0; j < n; ++j) qv[j] = q[j];
      forward_kinematics(st.robot, kin, qv);
      const Eigen::Vector3d c = st.scene.canvas.to_canvas(kin.X_WT.translation());
      if (c.x() > -0.01 && c.x() < cs.width + 0.01 && c.y() > -0.01 && c.y() < cs.height + 0.01)
        lowest_outside = std::min(lowest_outside, c.z());
      // Nowhere (wells, cup, rag included) below the canvas plane outside a stroke.
      lowest_plane = std::min(lowest_plane, c.z());
    }
  }
  EXPECT_LE(worst_v, 1.0 + 1e-9);
  EXPECT_LE(worst_a, 1.0 + 1e-9);
  EXPECT_LE(worst_j, 1.0 + 1e-3);  // finite differences of the acceleration
  EXPECT_GE(lowest_outside, 0.0) << "brush below the canvas plane outside a stroke";
  EXPECT_GE(lowest_plane, -1e-9) << "brush below the canvas plane at a well, the cup or the rag";

  // The TCP on each stroke's drag-led path during its paint piece.
  ASSERT_EQ(r.paint_times.size(), 20U);
  double worst_xy = 0.0, worst_z = 0.0;
  for (int k = 0; k < 20; ++k) {
    const planner::Stroke& s = plan.strokes[k];
    const std::vector<Eigen::Vector3d> line = drag_led_paint_points(s, st.brush, DragLead{}, 2e-5);
    const auto [t0, t1] = r.paint_times[k];
    for (double t = t0; t <= t1; t += 2e-3) {
      tr.at_time(t, q, qd, qdd);
      for (int j = 0; j < n; ++j) qv[j] = q[j];
      forward_kinematics(st.robot, kin, qv);
      const Eigen::Vector3d c = st.scene.canvas.to_canvas(kin.X_WT.translation());
      double best = 1e9;
      int best_i = 0;
      for (int i = 0; i < static_cast<int>(line.size()); ++i) {
        const double d = (line[i] - c).norm();
        if (d < best) {
          best = d;
          best_i = i;
        }
      }
      worst_xy = std::max(worst_xy, (line[best_i] - c).head<2>().norm());
      worst_z = std::max(worst_z, std::abs(c.z() - line[best_i].z()));
    }
  }
  EXPECT_LE(worst_xy, 2e-4);
  EXPECT_LE(worst_z, 2e-4);
  std::printf("routine: duration %.1f s, dips %d, cleanings %d, worst v %.3f a %.3f j %.3f of the limits, "
              "drag-led path error %.2e m, depth error %.2e m, lowest tip over the canvas outside strokes %.4f m, "
              "anywhere outside strokes %.4f m\n",
              tr.duration(), r.dips, r.cleanings, worst_v, worst_a, worst_j, worst_xy, worst_z, lowest_outside, lowest_plane);

  // Labels: every stroke once, in plan order; dips name a well.
  const auto segs = tr.segments();
  int next_stroke = 0;
  for (const auto& s : segs) {
    if (s.kind == "stroke") {
      EXPECT_EQ(s.index, next_stroke++);
    }
    if (s.kind == "dip") {
      EXPECT_GE(s.index, 0);
    }
  }
  EXPECT_EQ(next_stroke, 20);

  // The file: sampled, round-trips through the strict reader.
  TrajectoryFile file = sample_trajectory(tr, st.robot, 20.0);
  file.strokes = r.strokes;
  file.dips = r.dips;
  file.cleanings = r.cleanings;
  const auto path = std::filesystem::temp_directory_path() / "sfrida_routine_test_traj.json";
  write_trajectory(path, file);
  const TrajectoryFile back = read_trajectory(path);
  EXPECT_EQ(back.samples.size(), file.samples.size());
  EXPECT_EQ(back.segments, file.segments);
  EXPECT_EQ(back.joint_names, file.joint_names);
  EXPECT_NEAR(back.samples.back().t, tr.duration(), 1e-9);
  std::filesystem::remove(path);
}

TEST(PaintingRoutine, PaintPiecesRunAtTheBrushSpeed) {
  // Each paint piece is timed rest to rest; its speed limit is the brush
  // speed unless the joints' jerk through the path's corners holds it lower.
  // With even knots, blended corners and parabolic spline ends none does, so
  // a piece takes its length at the brush speed plus the ramps. Without the
  // blend (paint_blend_radius 0) the press profile's knees hold it lower.
  const RoutineSetup st = make_setup();
  planner::Plan plan = make_plan(20);
  for (planner::Stroke& s : plan.strokes) {
    s.z = std::max(s.z, 0.8);              // deep: steep knees
    s.length = std::max(s.length, 0.04);   // long: the ramps take little of the time
  }
  auto slowest = [&](double blend) {
    PaintingRoutineOptions opt;
    opt.paint_blend_radius = blend;
    const PaintingRoutine r = build_painting_routine(plan, st.robot, st.scene, st.brush, st.home, opt);
    double worst = 0.0;
    for (std::size_t k = 0; k < plan.strokes.size(); ++k) {
      const std::vector<Eigen::Vector3d> p = drag_led_paint_points(plan.strokes[k], st.brush, DragLead{}, 5e-4);
      double length = 0.0;
      for (std::size_t i = 1; i < p.size(); ++i) length += (p[i] - p[i - 1]).norm();
      const auto [t0, t1] = r.paint_times[k];
      worst = std::max(worst, (t1 - t0) / (length / opt.max_brush_speed));
    }
    return worst;
  };
  const double blended = slowest(0.0015), sharp = slowest(0.0);
  std::printf("paint piece duration / (length / brush speed), slowest of 20: blended %.3f, sharp corners %.3f\n", blended,
              sharp);
  EXPECT_LT(blended, 1.2);
  EXPECT_GT(sharp, 1.3 * blended);
}

// The patch, dragged like a trailer at the trail distance behind the tip,
// runs along the centreline at the planned press depth.
TEST(PaintingRoutine, DragLedPathKeepsThePatchOnTheCentreline) {
  const BrushSpec brush = load_brush(kModels, "round_8mm");
  const DragLead lead;
  EXPECT_EQ(bristle_trail(brush, 0.0, lead), 0.0);
  for (double p = 0.0005; p < brush.press_range; p += 0.0005)
    EXPECT_GT(bristle_trail(brush, p, lead), bristle_trail(brush, p - 0.0005, lead));
  for (const planner::Stroke& s : {planner::Stroke{.x = 0.1, .y = 0.1, .angle = 0.4, .length = 0.05, .bend = 0.0, .z = 0.5},
                          planner::Stroke{.x = 0.1, .y = 0.1, .angle = -2.0, .length = 0.04, .bend = 0.012, .z = 0.8},
                          planner::Stroke{.x = 0.1, .y = 0.1, .angle = 1.0, .length = 0.004, .bend = 0.0, .z = 0.9}}) {
    const double spacing = 5e-4;
    const auto pts = drag_led_paint_points(s, brush, lead, spacing);
    ASSERT_GE(pts.size(), 2U);
    const Eigen::Vector2d c0 = planner::centerline_point(s, 0.0), c1 = planner::centerline_point(s, 1.0);
    const Eigen::Vector2d T1 = planner::centerline_tangent(s, 1.0).normalized();
    const double p0 = planner::press_depth_at(s.z, 0.0) * brush.press_range, p1 = planner::press_depth_at(s.z, 1.0) * brush.press_range;
    // Starts where the press piece ends; ends led by the end's trail along the end tangent.
    EXPECT_LT((pts.front() - Eigen::Vector3d(c0.x(), c0.y(), -p0)).norm(), 1e-12);
    const Eigen::Vector2d end = c1 + bristle_trail(brush, p1, lead) * T1;
    EXPECT_LT((pts.back().head<2>() - end).norm(), 1e-9);
    EXPECT_NEAR(pts.back().z(), -p1, 1e-12);
    for (std::size_t i = 1; i < pts.size(); ++i) EXPECT_LE((pts[i] - pts[i - 1]).norm(), spacing + 1e-12);
    // Trailer kinematics, stepped along the tip path: the patch moves towards
    // the tip and stays on the centreline (up to the discretisation).
    const auto fine = drag_led_paint_points(s, brush, lead, 1e-5);
    const auto line = planner::sample_centerline(s, 2001);
    Eigen::Vector2d patch = c0;
    double worst = 0.0;
    for (const Eigen::Vector3d& tip : fine) {
      const double trail = bristle_trail(brush, -tip.z(), lead);
      const Eigen::Vector2d d = tip.head<2>() - patch;
      if (d.norm() > trail) patch += (d.norm() - trail) * d.normalized();
      double best = 1e9;
      for (const auto& c : line) best = std::min(best, (c - patch).norm());
      worst = std::max(worst, best);
    }
    EXPECT_LT(worst, 0.25e-3) << "stroke angle " << s.angle << " bend " << s.bend;
    EXPECT_LT((patch - c1).norm(), 0.5e-3);
    std::printf("drag-led stroke (L %.0f mm, bend %.0f mm, z %.1f): %zu points, patch within %.3f mm of the centreline\n",
                s.length * 1e3, s.bend * 1e3, s.z, pts.size(), worst * 1e3);
    // Without the lead: the centreline at the press profile.
    const auto plain = drag_led_paint_points(s, brush, DragLead{.enabled = false}, spacing);
    for (const auto& p : plain) {
      double best = 1e9;
      for (const auto& c : line) best = std::min(best, (c - p.head<2>()).norm());
      EXPECT_LT(best, 1e-4);
    }
  }
}

// The trail is the brush's: its spec's drag_trail_scale (absent from a file:
// 0.78), overridable in DragLead; each shipped brush carries its own value.
TEST(PaintingRoutine, DragTrailIsThePropertyOfTheBrush) {
  BrushSpec brush = load_brush(kModels, "round_8mm");
  const double p = 0.004, reach = std::sqrt(2.0 * brush.tuft_length * p - p * p);
  EXPECT_NEAR(bristle_trail(brush, p, DragLead{}), brush.drag_trail_scale * reach, 1e-15);
  brush.drag_trail_scale = 0.2;
  EXPECT_NEAR(bristle_trail(brush, p, DragLead{}), 0.2 * reach, 1e-15);
  EXPECT_NEAR(bristle_trail(brush, p, DragLead{.scale = 0.5}), 0.5 * reach, 1e-15);
  // The lead follows the brush: a shorter trail, a shorter lead at the end.
  const planner::Stroke s{.x = 0.1, .y = 0.1, .angle = 0.0, .length = 0.05, .bend = 0.0, .z = 0.5};
  const double end_soft = drag_led_paint_points(s, brush, DragLead{.scale = 0.9}, 5e-4).back().x();
  const double end_stiff = drag_led_paint_points(s, brush, DragLead{}, 5e-4).back().x();
  const double p1 = planner::press_depth_at(s.z, 1.0) * brush.press_range;
  const double reach1 = std::sqrt(2.0 * brush.tuft_length * p1 - p1 * p1);
  EXPECT_NEAR(end_soft - end_stiff, (0.9 - 0.2) * reach1, 1e-9);

  // The field: optional (absent = 0.78), round trips, range checked.
  nlohmann::json j = to_json(BrushSpec{});
  j.erase("drag_trail_scale");
  EXPECT_EQ(brush_spec_from_json(j, "old.json").drag_trail_scale, kDragTrailScaleUnmeasured);
  EXPECT_EQ(kDragTrailScaleUnmeasured, 0.78);  // the model before the field: old files keep their lead
  j["drag_trail_scale"] = 0.3;
  EXPECT_EQ(brush_spec_from_json(j, "b.json").drag_trail_scale, 0.3);
  j["drag_trail_scale"] = -0.1;
  EXPECT_THROW(brush_spec_from_json(j, "b.json"), InputError);
  j["drag_trail_scale"] = "big";
  EXPECT_THROW(brush_spec_from_json(j, "b.json"), InputError);

  // Every shipped brush states its measured value (docs/twin.md, "Drag trail per brush").
  for (const auto& e : std::filesystem::directory_iterator(kModels / "brushes")) {
    if (e.path().extension() != ".json") continue;
    const nlohmann::json f = parse_json_file(e.path());
    EXPECT_TRUE(f.contains("drag_trail_scale")) << e.path();
    const BrushSpec b = read_brush_spec(e.path());
    EXPECT_GT(b.drag_trail_scale, 0.0) << e.path();
  }
  // The stiff tuft hardly folds back (docs/twin.md): far less trail than the default.
  EXPECT_LE(load_brush(kModels, "round_8mm_stiff").drag_trail_scale, BrushSpec{}.drag_trail_scale);
  EXPECT_EQ(load_brush(kModels, "round_8mm"), BrushSpec{});
}

// CIELAB, not sRGB: a 30 % grey is nearer the 10 % grey in sRGB but the 52 % grey in lightness.
TEST(PaintingRoutine, WellOfStrokeIsTheNearestPaletteColourInCielab) {
  planner::Plan plan;
  plan.palette = {{0.1, 0.1, 0.1}, {0.52, 0.52, 0.52}};
  planner::Stroke s;
  s.color = {0.3, 0.3, 0.3};
  EXPECT_EQ(well_of_stroke(plan, s, 6), 1);
  s.palette_index = 0;
  EXPECT_EQ(well_of_stroke(plan, s, 6), 0);
  s.palette_index = 7;
  EXPECT_EQ(well_of_stroke(plan, s, 6), 1) << "modulo the wells";
  // Without a palette: the plan's distinct stroke colors, as the twin fills its wells.
  planner::Plan bare;
  for (const Rgb c : {Rgb{0.9, 0.1, 0.1}, Rgb{0.1, 0.1, 0.9}, Rgb{0.9, 0.1, 0.1}, Rgb{0.1, 0.8, 0.1}}) {
    planner::Stroke t;
    t.color = c;
    bare.strokes.push_back(t);
  }
  ASSERT_EQ(plan_well_colors(bare, 12).size(), 3U);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(well_of_stroke(bare, bare.strokes[k], 12), k == 3 ? 2 : k % 2) << k;
  EXPECT_EQ(plan_well_colors(plan, 1).size(), 1U);
}

// Motion::cartesian_min_jerk is the same routine (schedule, wells, dip depth,
// stroke paths) moved by straight min-jerk lines, IK'd at every 4 ms sample.
TEST(PaintingRoutine, MinJerkMotionIsTheSameRoutineSampledEveryPeriod) {
  const RoutineSetup st = make_setup();
  const planner::Plan plan = make_plan(20);
  const PaintingRoutine otg = build_painting_routine(plan, st.robot, st.scene, st.brush, st.home);
  PaintingRoutineOptions o;
  o.motion = Motion::cartesian_min_jerk;
  const PaintingRoutine mj = build_painting_routine(plan, st.robot, st.scene, st.brush, st.home, o);
  EXPECT_EQ(mj.strokes, otg.strokes);
  EXPECT_EQ(mj.dips, otg.dips);
  EXPECT_EQ(mj.cleanings, otg.cleanings);
  auto tools = [](const JointTrajectory& tr) {  // the segments that are not travel
    std::vector<std::pair<std::string, int>> out;
    for (const auto& s : tr.segments())
      if (s.kind != "travel") out.emplace_back(s.kind, s.index);
    return out;
  };
  EXPECT_EQ(tools(mj.trajectory), tools(otg.trajectory));
  ASSERT_EQ(mj.paint_times.size(), 20U);

  // On the 4 ms grid; the lowest tip in each dip is dip_depth under the well's surface; ends at home.
  const double dt = o.min_jerk.sample_period;
  EXPECT_EQ(dt, kTwinSamplePeriod);
  const double steps = mj.trajectory.duration() / dt;
  EXPECT_NEAR(steps, std::round(steps), 1e-6);
  KinematicsData kin(st.robot);
  Eigen::VectorXd q, qd, qdd;
  JointVector qv(st.robot.dof());
  std::vector<double> lowest(st.scene.palette.wells.size(), 1.0);
  const double vmax = st.robot.velocity_limits().maxCoeff();
  double worst_v = 0;
  for (long i = 0; i <= static_cast<long>(std::round(steps)); ++i) {
    const std::size_t piece = mj.trajectory.at_time(i * dt, q, qd, qdd);
    for (int j = 0; j < st.robot.dof(); ++j) qv[j] = q[j];
    worst_v = std::max(worst_v, qd.cwiseAbs().maxCoeff());
    forward_kinematics(st.robot, kin, qv);
    const SegmentLabel& label = mj.trajectory.pieces()[piece].label;
    if (label.kind == SegmentKind::dip)
      lowest[static_cast<std::size_t>(label.index)] =
          std::min(lowest[static_cast<std::size_t>(label.index)], kin.X_WT.translation().z());
  }
  EXPECT_LT(worst_v, vmax);
  const Eigen::Vector3d end_tcp = kin.X_WT.translation();
  forward_kinematics(st.robot, kin, st.home);
  EXPECT_LT((end_tcp - kin.X_WT.translation()).norm(), 1e-4) << "ends at home";
  int dipped = 0;
  for (std::size_t w = 0; w < lowest.size(); ++w) {
    if (lowest[w] == 1.0) continue;
    ++dipped;
    const double expect = std::max(st.scene.palette.wells[w].z() - o.dip_depth, st.scene.canvas.origin_W.z() + 0.0005);
    EXPECT_NEAR(lowest[w], expect, 1e-4) << "well " << w;
  }
  EXPECT_EQ(dipped, 3);
}

// A sampled piece gives its samples on the grid, linear between them, the last held.
TEST(JointTrajectory, SampledPathIsLinearBetweenItsSamples) {
  SampledPath p;
  p.dt = 0.004;
  for (double v : {0.0, 1.0, 3.0}) {
    p.q.push_back(Eigen::VectorXd::Constant(2, v));
    p.qd.push_back(Eigen::VectorXd::Constant(2, 2 * v));
    p.qdd.push_back(Eigen::VectorXd::Zero(2));
  }
  JointTrajectory tr(2);
  tr.append_samples(p, {SegmentKind::travel, -1}, false);
  EXPECT_DOUBLE_EQ(tr.duration(), 0.008);
  Eigen::VectorXd q, qd, qdd;
  tr.at_time(0.004, q, qd, qdd);
  EXPECT_EQ(q[0], 1.0);
  EXPECT_EQ(qd[1], 2.0);
  tr.at_time(0.006, q, qd, qdd);
  EXPECT_NEAR(q[0], 2.0, 1e-12);
  tr.at_time(1.0, q, qd, qdd);
  EXPECT_EQ(q[1], 3.0);
}

TEST(PaintingRoutine, UnreachableStrokeIsAnInputError) {
  RoutineSetup st = make_setup();
  planner::Plan plan = make_plan(2);
  st.scene.canvas.origin_W = Eigen::Vector3d(2.0, 0.0, 0.0);  // far out of reach
  EXPECT_THROW(build_painting_routine(plan, st.robot, st.scene, st.brush, st.home), InputError);
}

}  // namespace
}  // namespace sfrida::sim
