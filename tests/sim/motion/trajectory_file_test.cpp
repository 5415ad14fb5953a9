// Brush paths, path timing and the sfrida.trajectory file.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sfrida/motion/brush_path.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/motion/path_timing.hpp"
#include "sfrida/motion/trajectory_file.hpp"

namespace sfrida::sim {
namespace {

TEST(BrushPath, HoverPressFollowLift) {
  planner::Stroke s;
  s.x = 0.1;
  s.y = 0.05;
  s.length = 0.05;
  s.bend = 0.01;
  s.z = 0.7;
  const double range = 0.008;
  const StrokeBrushPath p = stroke_brush_path(s, range);
  ASSERT_EQ(p.pieces.size(), 4U);
  EXPECT_NEAR(p.hover_C().z(), 0.030, 1e-15);
  EXPECT_NEAR(p.pieces[0].points_C.back().z(), 0.005, 1e-15);
  EXPECT_NEAR(p.pieces[1].points_C.back().z(), -0.2 * range, 1e-15);
  EXPECT_NEAR(p.end_C().z(), 0.040, 1e-15);
  const auto& paint = p.pieces[2].points_C;
  for (std::size_t i = 0; i < paint.size(); ++i) {
    const double t = static_cast<double>(i) / (paint.size() - 1);
    EXPECT_NEAR((paint[i].head<2>() - planner::centerline_point(s, t)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(paint[i].z(), -planner::press_depth_at(s.z, t) * range, 1e-15);
    if (i > 0) {
      EXPECT_LE((paint[i] - paint[i - 1]).norm(), 0.0005 + 1e-12);
    }
  }
}

TEST(BrushPath, EvenlySpacedStepsEquallyAlongThePolyline) {
  // An L of 3 mm then 1 mm, points 1 mm and then 0.25 mm apart, one repeated.
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i <= 3; ++i) p.emplace_back(1e-3 * i, 0.0, 0.0);
  p.emplace_back(3e-3, 0.0, 0.0);
  for (int i = 1; i <= 4; ++i) p.emplace_back(3e-3, 0.25e-3 * i, 0.0);
  const std::vector<Eigen::Vector3d> e = evenly_spaced(p);
  ASSERT_EQ(e.size(), 5U);  // 4 mm in steps of the longest segment, 1 mm
  EXPECT_EQ(e.front(), p.front());
  EXPECT_EQ(e.back(), p.back());
  for (std::size_t i = 1; i < e.size(); ++i) {
    const double along = e[i].x() + e[i].y();  // arc length on this L
    EXPECT_NEAR(along, 1e-3 * static_cast<double>(i), 1e-15);
    EXPECT_TRUE(std::abs(e[i].y()) < 1e-18 || std::abs(e[i].x() - 3e-3) < 1e-18) << "off the polyline at " << i;
  }
  EXPECT_EQ(evenly_spaced({p.front(), p.front()}).size(), 1U);
}

TEST(BrushPath, BlendCornersRoundsACornerAndKeepsEndsAndLines) {
  // A straight run stays put; a corner of 0.3 rad in the middle moves inwards
  // by about 0.3 * radius / 6 and its curvature spreads over the radius.
  const double radius = 0.0015, h = 0.0005, angle = 0.3;
  std::vector<Eigen::Vector3d> line, corner;
  for (int i = 0; i <= 40; ++i) line.emplace_back(h * i, 0.5 * h * i, 0.0);
  for (int i = -20; i <= 20; ++i)
    corner.emplace_back(h * i, 0.0, i < 0 ? 0.0 : h * i * std::tan(angle));  // z bends up by `angle` at x = 0
  const std::vector<Eigen::Vector3d> l = blend_corners(line, radius);
  for (std::size_t i = 0; i < line.size(); ++i) EXPECT_NEAR((l[i] - line[i]).norm(), 0.0, 1e-15) << i;
  const std::vector<Eigen::Vector3d> c = blend_corners(corner, radius);
  ASSERT_EQ(c.size(), corner.size());
  EXPECT_EQ(c.front(), corner.front());
  EXPECT_EQ(c.back(), corner.back());
  double moved = 0.0, sharpest_before = 0.0, sharpest_after = 0.0;
  for (std::size_t i = 1; i + 1 < c.size(); ++i) {
    moved = std::max(moved, (c[i] - corner[i]).norm());
    sharpest_before = std::max(sharpest_before, (corner[i + 1] - 2.0 * corner[i] + corner[i - 1]).norm());
    sharpest_after = std::max(sharpest_after, (c[i + 1] - 2.0 * c[i] + c[i - 1]).norm());
  }
  EXPECT_NEAR(moved, angle * radius / 6.0, 0.2 * angle * radius / 6.0);
  // The kink's second difference (curvature times h^2) spread over the kernel:
  // its peak is the kernel's largest weight, 1/3 for a radius of 3 knots.
  EXPECT_LT(sharpest_after, 0.4 * sharpest_before);
  EXPECT_EQ(blend_corners(corner, 0.0), corner);
}

TEST(PathTiming, ParabolicEndsLeaveTheSpeedToTheLimits) {
  // A joint path of constant curvature, q = 30 s^2: the spline's ends run out
  // parabolically, so it is the parabola itself (no third derivative), and the
  // jerk bound does not hold the speed below the path limit. With natural
  // ends (second derivative 0 there) the end intervals would carry a third
  // derivative of 60 / h.
  std::vector<double> s;
  std::vector<Eigen::VectorXd> q;
  const double h = 0.0005;
  for (int i = 0; i <= 100; ++i) {
    s.push_back(h * i);
    q.push_back(Eigen::VectorXd::Constant(1, 30.0 * h * i * h * i));
  }
  // A jerk limit at which natural ends hold the speed below the 0.05 m/s
  // path limit (0.034 m/s, measured with the natural ends put back).
  PathTimingLimits lim{{10.0}, {100.0}, {20.0}, 0.05, 1.0, 50.0};
  const TimedPath path(s, q, lim);
  EXPECT_EQ(path.path_speed_limit(), 0.05);
  for (double x : {0.25 * h, 17.5 * h, 99.5 * h}) EXPECT_NEAR(path.at_path(x)[0], 30.0 * x * x, 1e-15) << x;
}

TEST(PathTiming, JointLimitsHoldAlongACurvedPath) {
  // A 2-joint path with curvature: q = (sin 20 s, s^2 * 30), s in [0, 0.1].
  std::vector<double> s;
  std::vector<Eigen::VectorXd> q;
  for (int i = 0; i <= 200; ++i) {
    const double x = 0.1 * i / 200.0;
    s.push_back(x);
    q.push_back(Eigen::Vector2d(std::sin(20 * x), 30 * x * x));
  }
  PathTimingLimits lim{{1.0, 0.5}, {2.0, 2.0}, {20.0, 20.0}, 0.2, 1.0, 50.0};
  const TimedPath path(s, q, lim);
  Eigen::VectorXd a, ad, add, prev;
  double worst = 0;
  for (double t = 0; t <= path.duration(); t += 1e-3) {
    path.at_time(t, a, ad, add);
    for (int j = 0; j < 2; ++j) {
      worst = std::max({worst, std::abs(ad[j]) / lim.max_velocity[j], std::abs(add[j]) / lim.max_acceleration[j]});
      if (prev.size() == 2) worst = std::max(worst, std::abs(add[j] - prev[j]) / 1e-3 / lim.max_jerk[j] / (1 + 1e-3));
    }
    prev = add;
  }
  EXPECT_LE(worst, 1.0 + 1e-9);
  path.at_time(path.duration(), a, ad, add);
  EXPECT_NEAR(a[0], std::sin(2.0), 1e-12);
  EXPECT_NEAR(ad.norm(), 0.0, 1e-12);
  EXPECT_THROW(TimedPath({0.0, 0.0}, {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)}, lim), InputError);
}

TEST(TrajectoryFile, RoundTripAndStrictReader) {
  TrajectoryFile f;
  f.robot = "xarm6";
  f.rate = 50;
  f.duration = 0.02;
  f.joint_names = {"j1", "j2"};
  f.strokes = 1;
  f.segments = {{"travel", -1, 0.0, 0.01}, {"stroke", 0, 0.01, 0.02}};
  f.samples = {{0.0, 0, {0.1, 0.2}, {0, 0}, {0.3, 0, 0.2, 1, 0, 0, 0}},
               {0.02, 1, {0.2, 0.3}, {0, 0}, {0.31, 0, 0.2, 1, 0, 0, 0}}};
  const auto j = to_json(f);
  EXPECT_EQ(trajectory_from_json(j, "t.json"), f);
  auto bad = j;
  bad["extra"] = 1;
  EXPECT_THROW(trajectory_from_json(bad, "t.json"), InputError);
  bad = j;
  bad["version"] = 2;
  EXPECT_THROW(trajectory_from_json(bad, "t.json"), InputError);
  bad = j;
  bad["samples"]["q"][1] = {0.1};
  try {
    trajectory_from_json(bad, "t.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("samples.q[1]"), std::string::npos) << e.what();
  }
  bad = j;
  bad["segments"][0]["kind"] = "dance";
  EXPECT_THROW(trajectory_from_json(bad, "t.json"), InputError);
}

}  // namespace
}  // namespace sfrida::sim
