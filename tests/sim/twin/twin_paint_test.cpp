// The twin paints where the plan says, only through contact, and the brush's
// paint load follows dips and cleaning.
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/stroke/stroke.hpp"
#include "sim/twin/twin_test_util.hpp"

namespace sfrida::sim::test {
namespace {

// Planned footprint: the centreline swept by a disc of the default stroke
// model's width at the local press depth.
std::vector<char> planned_mask(const planner::Stroke& s, const CanvasRaster& r) {
  const planner::BrushModel model;
  std::vector<char> mask(static_cast<std::size_t>(r.width_px) * r.height_px, 0);
  for (int i = 0; i <= 400; ++i) {
    const double t = i / 400.0;
    const Eigen::Vector2d uv = r.to_pixel(planner::centerline_point(s, t));
    const double rad = 0.5 * model.width_at(planner::press_depth_at(s.z, t)) * r.scale();
    for (int v = static_cast<int>(uv.y() - rad) - 1; v <= static_cast<int>(uv.y() + rad) + 1; ++v)
      for (int u = static_cast<int>(uv.x() - rad) - 1; u <= static_cast<int>(uv.x() + rad) + 1; ++u) {
        if (u < 0 || v < 0 || u >= r.width_px || v >= r.height_px) continue;
        const double du = u + 0.5 - uv.x(), dv = v + 0.5 - uv.y();
        if (du * du + dv * dv <= rad * rad) mask[static_cast<std::size_t>(v) * r.width_px + u] = 1;
      }
  }
  return mask;
}

Eigen::Vector2d centroid(const std::vector<char>& m, const CanvasRaster& r) {
  Eigen::Vector2d sum(0, 0);
  double n = 0;
  for (int v = 0; v < r.height_px; ++v)
    for (int u = 0; u < r.width_px; ++u)
      if (m[static_cast<std::size_t>(v) * r.width_px + u]) {
        sum += r.to_canvas({u + 0.5, v + 0.5});
        n += 1;
      }
  return n > 0 ? Eigen::Vector2d(sum / n) : Eigen::Vector2d(-1, -1);
}

class OneStroke : public TwinTest, public ::testing::WithParamInterface<bool> {};

TEST_P(OneStroke, PaintsWhereThePlanPutIt) {
  const planner::Plan plan = one_stroke_plan();
  Twin twin(config_for(plan));
  const TwinTrajectory traj = routine_for(twin, plan, GetParam() ? Motion::joint_otg : Motion::cartesian_min_jerk);
  const TwinRunResult r = twin.run(traj, 0, traj.segments.size(), 0.0);
  ASSERT_EQ(r.status, TwinStatus::ok) << r.message;
  PaintBuffer& paint = twin.paint();
  const CanvasRaster& raster = paint.raster();
  std::vector<char> painted(static_cast<std::size_t>(raster.width_px) * raster.height_px, 0);
  for (int v = 0; v < raster.height_px; ++v)
    for (int u = 0; u < raster.width_px; ++u) painted[static_cast<std::size_t>(v) * raster.width_px + u] = paint.amount(u, v) > 0.05;
  const auto planned = planned_mask(plan.strokes[0], raster);
  long inter = 0, uni = 0, np = 0;
  for (std::size_t i = 0; i < painted.size(); ++i) {
    inter += painted[i] && planned[i];
    uni += painted[i] || planned[i];
    np += painted[i];
  }
  ASSERT_GT(np, 0) << "nothing painted";
  const double iou = static_cast<double>(inter) / static_cast<double>(uni);
  const double offset = (centroid(painted, raster) - centroid(planned, raster)).norm();
  const Eigen::Vector2d d = centroid(painted, raster) - centroid(planned, raster);
  const Eigen::Vector2d dir(std::cos(plan.strokes[0].angle), std::sin(plan.strokes[0].angle));
  std::printf("offset along the stroke %.3f mm, across %.3f mm\n", d.dot(dir) * 1000, (d.x() * dir.y() - d.y() * dir.x()) * 1000);
  std::printf("one stroke (%s): centroid offset %.3f mm, IoU %.3f (painted %ld texels)\n", GetParam() ? "painting routine" : "twin routine", offset * 1000, iou, np);
  RecordProperty("centroid_offset_mm", std::to_string(offset * 1000));
  RecordProperty("iou", std::to_string(iou));
  // Issue 5's acceptance, for both routines (the painting routine is the default).
  EXPECT_GE(iou, 0.5);
  EXPECT_LT(offset, 0.002);
}
INSTANTIATE_TEST_SUITE_P(Routines, OneStroke, ::testing::Bool());

// The drag trail is the brush's (its spec's drag_trail_scale): the stiff tuft
// hardly folds back, so led by its own measured trail its stroke lands where
// planned, and led by the flat tuft's old trail (0.83) it lands ahead of the plan.
TEST_F(TwinTest, StiffBrushLandsWithItsOwnDragTrail) {
  planner::Plan plan = one_stroke_plan();
  plan.brush = "round_8mm_stiff";
  auto run = [&](const DragLead& lead) {
    Twin twin(config_for(plan));
    const auto& c = twin.config();
    JointVector home(c.robot.dof());
    for (int j = 0; j < c.robot.dof(); ++j) home[j] = c.home[static_cast<std::size_t>(j)];
    PaintingRoutineOptions o;
    o.drag = lead;
    const TwinTrajectory traj = sample_for_twin(build_painting_routine(plan, c.robot, c.layout, c.brush, home, o).trajectory, kTwinSamplePeriod);
    const TwinRunResult r = twin.run(traj, 0, traj.segments.size(), 0.0);
    EXPECT_EQ(r.status, TwinStatus::ok) << r.message;
    const CanvasRaster& raster = twin.paint().raster();
    std::vector<char> painted(static_cast<std::size_t>(raster.width_px) * raster.height_px, 0);
    for (int v = 0; v < raster.height_px; ++v)
      for (int u = 0; u < raster.width_px; ++u)
        painted[static_cast<std::size_t>(v) * raster.width_px + u] = twin.paint().amount(u, v) > 0.05;
    const auto planned = planned_mask(plan.strokes[0], raster);
    long inter = 0, uni = 0;
    for (std::size_t i = 0; i < painted.size(); ++i) {
      inter += painted[i] && planned[i];
      uni += painted[i] || planned[i];
    }
    const Eigen::Vector2d d = centroid(painted, raster) - centroid(planned, raster);
    const Eigen::Vector2d dir(std::cos(plan.strokes[0].angle), std::sin(plan.strokes[0].angle));
    return std::array<double, 3>{d.norm(), d.dot(dir), uni > 0 ? static_cast<double>(inter) / static_cast<double>(uni) : 0.0};
  };
  const BrushSpec stiff = load_brush(SFRIDA_SOURCE_DIR "/models", "round_8mm_stiff");
  const auto own = run(DragLead{});
  constexpr double kOverLead = 0.83;
  const auto other = run(DragLead{.scale = kOverLead});
  std::printf("round_8mm_stiff, its trail scale %.2f: offset %.3f mm (along %.3f), IoU %.3f; led by %.2f: %.3f mm (along %.3f), IoU %.3f\n",
              stiff.drag_trail_scale, own[0] * 1e3, own[1] * 1e3, own[2], kOverLead, other[0] * 1e3,
              other[1] * 1e3, other[2]);
  EXPECT_LT(own[0], 0.002);
  EXPECT_GE(own[2], 0.5);
  EXPECT_GT(other[1], 0.0015);  // led too far: the paint lands ahead
  EXPECT_LT(own[0], other[0]);
}

TEST_F(TwinTest, NoPaintWithoutContact) {
  const planner::Plan plan = one_stroke_plan();
  Twin twin(config_for(plan));
  // Load the brush fully, then hover: hold home for a while.
  for (int k = 0; k < twin.brush_load().size(); ++k) twin.brush_load().reload(k, ks_from_rgb({0.8, 0.1, 0.1}), 10.0);
  TwinTrajectory hover;
  hover.dof = twin.config().robot.dof();
  hover.dt = kTwinSamplePeriod;
  for (int i = 0; i < 250; ++i)
    for (double q : twin.config().home) {
      hover.q.push_back(q);
      hover.qd.push_back(0);
      hover.qdd.push_back(0);
    }
  hover.segments = {{SegmentKind::travel, -1, -1, 0, 250}};
  ASSERT_EQ(twin.run(hover, 0, 1, 0.0).status, TwinStatus::ok);
  EXPECT_EQ(twin.paint().total_volume(), 0.0);
  EXPECT_EQ(twin.stats().canvas_contacts, 0);
  const auto& bytes = twin.paint().rgb8();
  for (unsigned char b : bytes) ASSERT_EQ(b, 255);
}

TEST_F(TwinTest, DipColoursTheBristlesAndCleaningRemovesIt) {
  planner::Plan plan = one_stroke_plan(0.12, 0.1, 0.0, 0.03, 0.5, {0.9, 0.1, 0.1});
  planner::Stroke second = plan.strokes[0];
  second.y = 0.05;
  second.color = {0.1, 0.1, 0.9};
  plan.strokes.push_back(second);
  plan.palette = {{0.9, 0.1, 0.1}, {0.1, 0.1, 0.9}};
  Twin twin(config_for(plan));
  const TwinTrajectory traj = routine_for(twin, plan, Motion::cartesian_min_jerk);
  EXPECT_EQ(twin.brush_load().total_volume(), 0.0);
  std::size_t i = 0;
  auto run_through = [&](SegmentKind kind) {
    while (i < traj.segments.size() && traj.segments[i].kind != kind) ++i;
    ASSERT_LT(i, traj.segments.size());
    const TwinRunResult r = twin.run(traj, 0, i + 1, 0.0);
    ASSERT_EQ(r.status, TwinStatus::ok) << r.message;
    ++i;
  };
  // Fresh twin per prefix is slow; run the prefix once, then continue.
  run_through(SegmentKind::dip);
  const Rgb red = twin.brush_load().mean_color();
  EXPECT_GT(twin.brush_load().total_volume(), 0.5 * twin.brush_load().capacity_per_bristle() * twin.brush_load().size());
  EXPECT_GT(red.r, red.b + 0.3) << "a dip in the red well makes the bristles red";
  const std::size_t after_dip = i;
  while (i < traj.segments.size() && traj.segments[i].kind != SegmentKind::rag) ++i;
  ASSERT_LT(i, traj.segments.size());
  ASSERT_EQ(twin.run(traj, after_dip, i + 1, 0.0).status, TwinStatus::ok);
  EXPECT_GT(twin.stats().water_contacts, 0);
  EXPECT_GT(twin.stats().rag_contacts, 0);
  EXPECT_LT(twin.brush_load().total_volume(), 0.02 * twin.brush_load().capacity_per_bristle() * twin.brush_load().size())
      << "water and rag remove the paint";
}

// The paint thread applies the steps' paint in order, beside the physics:
// the canvas, the load, the stroke records, the video frames and the
// checkpoint state are those of the paint applied in line. Two crossing
// strokes of two colours, so the second picks up the first's wet paint.
TEST_F(TwinTest, PaintThreadGivesTheBitsOfThePaintInLine) {
  planner::Plan plan = one_stroke_plan(0.12, 0.10, 0.0, 0.05, 0.7, {0.9, 0.2, 0.1});
  planner::Stroke across = plan.strokes[0];
  across.x = 0.145;
  across.y = 0.075;
  across.angle = 1.5707963267948966;
  across.color = {0.1, 0.2, 0.9};
  plan.strokes.push_back(across);
  plan.palette = {{0.9, 0.2, 0.1}, {0.1, 0.2, 0.9}};
  struct Outcome {
    std::vector<double> canvas;
    std::string paint, load;  // their saved forms: every texel's layers and every bristle's load
    std::vector<StrokeRecord> strokes;
    std::vector<std::vector<unsigned char>> frames;
    TwinStageTimes times;
  };
  const auto paint_with = [&](bool thread) {
    TwinConfig config = config_for(plan);
    config.paint_thread = thread;
    config.video_width = 160;
    config.video_height = 90;
    config.video_inset_width = 48;
    Twin twin(config);
    const TwinTrajectory traj = routine_for(twin, plan, Motion::cartesian_min_jerk);
    Outcome o;
    twin.start_video([&](const RgbFrame& f) { o.frames.push_back(f.rgb); });
    TwinCallbacks cb;
    cb.video_period = 0.2;
    const TwinRunResult r = twin.run(traj, 0, traj.segments.size(), 0.0, cb);
    EXPECT_EQ(r.status, TwinStatus::ok) << r.message;
    twin.finish_video();
    o.canvas = twin.canvas_image().rgb;
    std::ostringstream paint, load;
    twin.paint().save(paint);
    twin.brush_load().save(load);
    o.paint = paint.str();
    o.load = load.str();
    o.strokes = twin.stats().strokes;
    o.times = twin.stage_times();
    return o;
  };
  const Outcome in_line = paint_with(false), threaded = paint_with(true);
  // The thread did the work (its stage was timed only there), and the work is the same.
  EXPECT_EQ(in_line.times.paint_thread, 0.0);
  EXPECT_GT(threaded.times.paint_thread, 0.0);
  EXPECT_EQ(threaded.canvas, in_line.canvas);
  EXPECT_TRUE(threaded.paint == in_line.paint);
  EXPECT_TRUE(threaded.load == in_line.load);
  EXPECT_EQ(threaded.frames, in_line.frames);
  ASSERT_EQ(threaded.strokes.size(), 2U);
  ASSERT_EQ(in_line.strokes.size(), 2U);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(threaded.strokes[k].contact_steps, in_line.strokes[k].contact_steps);
    EXPECT_EQ(threaded.strokes[k].max_force, in_line.strokes[k].max_force);
    EXPECT_EQ(threaded.strokes[k].deposited, in_line.strokes[k].deposited);
    EXPECT_EQ(threaded.strokes[k].picked_up, in_line.strokes[k].picked_up);
    EXPECT_EQ(threaded.strokes[k].load_after, in_line.strokes[k].load_after);
  }
  // What the comparison is about: paint laid, wet paint picked up by the
  // second stroke, and frames that change as the strokes appear.
  EXPECT_GT(in_line.strokes[0].deposited, 0.0);
  EXPECT_GT(in_line.strokes[1].picked_up, 0.0);
  ASSERT_GT(in_line.frames.size(), 20U);
  EXPECT_NE(in_line.frames.front(), in_line.frames.back());
}

}  // namespace
}  // namespace sfrida::sim::test
