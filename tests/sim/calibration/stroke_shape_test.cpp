// The twin's strokes look like a loaded round brush's (docs/twin.md#stroke-shape):
// width grows with press, no touch-down rosette, the same path at half speed
// lays the same paint, and a stroke across wet paint carries its color on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <span>

#include "sfrida/calibration/cutout.hpp"
#include "sfrida/calibration/stroke_probe.hpp"
#include "sfrida/stroke/render.hpp"
#include "sfrida/render/mujoco_runtime.hpp"
#include "sfrida/robot/robot_model.hpp"

namespace sfrida::sim::test {
namespace {

const std::filesystem::path kBrush = std::filesystem::path(SFRIDA_SOURCE_DIR) / "models/brushes/round_8mm.json";

planner::Stroke centred(double length, double z, double angle = 0.0, const Rgb& color = {0.12, 0.12, 0.45}) {
  planner::Plan p;
  planner::Stroke s;
  s.length = length;
  s.z = z;
  s.angle = angle;
  s.x = 0.5 * p.canvas.width - 0.5 * length * std::cos(angle);
  s.y = 0.5 * p.canvas.height - 0.5 * length * std::sin(angle);
  s.color = color;
  return s;
}

struct Painted {
  CoverageMap map;
  Image canvas;
};

Painted paint(std::vector<planner::Stroke> strokes, double speed_scale = 1.0) {
  planner::Plan plan;
  for (auto& s : strokes) {
    int k = -1;
    for (std::size_t i = 0; i < plan.palette.size(); ++i)
      if (plan.palette[i] == s.color) k = static_cast<int>(i);
    if (k < 0) {
      plan.palette.push_back(s.color);
      k = static_cast<int>(plan.palette.size()) - 1;
    }
    s.palette_index = k;
  }
  TwinPainterOptions options;
  options.routine.min_jerk.stroke_speed *= speed_scale;
  TwinPainter painter(kBrush, plan, options);
  painter.paint(strokes);
  return {coverage_map(painter.twin().paint()), painter.twin().canvas_image()};
}

TEST(StrokeShape, WidthGrowsWithPressWithoutRosettes) {
  install_mujoco_handlers();
  const planner::Stroke light = centred(0.035, 0.2), deep = centred(0.035, 0.8);
  const StrokeShape a = measure_stroke_shape(paint({light}).map, light, planner::BrushModel{});
  const StrokeShape b = measure_stroke_shape(paint({deep}).map, deep, planner::BrushModel{});
  std::printf("press 0.2: width %.2f mm, continuity %.2f, dots %d; press 0.8: width %.2f mm, continuity %.2f, dots %d\n",
              a.width * 1e3, a.continuity, a.dots, b.width * 1e3, b.continuity, b.dots);
  EXPECT_GE(b.width, 1.3 * a.width);
  EXPECT_GT(a.width, 0.002);
  EXPECT_GE(a.continuity, 0.7);
  EXPECT_GE(b.continuity, 0.7);
  EXPECT_EQ(a.dots, 0);
  EXPECT_EQ(b.dots, 0);
  EXPECT_GE(a.peak_coverage, 0.9);  // opaque where loaded
}

TEST(StrokeShape, HalfTheSpeedLaysTheSamePaint) {
  install_mujoco_handlers();
  const planner::Stroke s = centred(0.035, 0.5);
  const StrokeShape fast = measure_stroke_shape(paint({s}).map, s, planner::BrushModel{});
  const StrokeShape slow = measure_stroke_shape(paint({s}, 0.5).map, s, planner::BrushModel{});
  const double change = slow.coverage_sum / fast.coverage_sum - 1.0;
  std::printf("coverage %.1f mm^2 at full speed, %.1f mm^2 at half (%+.1f%%)\n", fast.coverage_sum * 1e6,
              slow.coverage_sum * 1e6, 100.0 * change);
  EXPECT_LT(std::abs(change), 0.10);
}

// Mean sRGB of the canvas over a disc [m].
Rgb mean_color(const Image& canvas, const CanvasRaster& raster, const Eigen::Vector2d& p_C, double radius) {
  const Eigen::Vector2d uv = raster.to_pixel(p_C);
  const double r = radius * raster.scale();
  Rgb sum{0, 0, 0};
  int n = 0;
  for (int v = static_cast<int>(uv.y() - r); v <= static_cast<int>(uv.y() + r); ++v)
    for (int u = static_cast<int>(uv.x() - r); u <= static_cast<int>(uv.x() + r); ++u) {
      const double du = u + 0.5 - uv.x(), dv = v + 0.5 - uv.y();
      if (du * du + dv * dv > r * r) continue;
      for (int c = 0; c < 3; ++c) sum[c] += canvas.rgb[3 * (static_cast<std::size_t>(v) * canvas.width + u) + c];
      ++n;
    }
  for (int c = 0; c < 3; ++c) sum[c] /= std::max(n, 1);
  return sum;
}

TEST(StrokeShape, AStrokeAcrossWetPaintCarriesItsColorOn) {
  install_mujoco_handlers();
  const Rgb red{0.75, 0.08, 0.06}, blue{0.10, 0.15, 0.60};
  const planner::Stroke across = centred(0.04, 0.6, 0.5 * std::acos(-1.0), red);  // vertical, through the centre
  const planner::Stroke b = centred(0.05, 0.5, 0.0, blue);                        // horizontal, crosses it at its middle
  const Painted alone = paint({b});
  const Painted crossed = paint({across, b});
  // Blue's paint 6-12 mm past the crossing.
  const Eigen::Vector2d past = planner::centerline_point(b, 0.5) + Eigen::Vector2d(0.009, 0.0);
  const Rgb c_alone = mean_color(alone.canvas, alone.map.raster, past, 0.0015);
  const Rgb c_crossed = mean_color(crossed.canvas, crossed.map.raster, past, 0.0015);
  std::printf("past the crossing: alone (%.3f %.3f %.3f), after crossing wet red (%.3f %.3f %.3f)\n", c_alone[0],
              c_alone[1], c_alone[2], c_crossed[0], c_crossed[1], c_crossed[2]);
  // Red pigment absorbs blue light: mixed into the blue it darkens it
  // (Kubelka-Munk), so downstream the blue reflectance falls.
  // Measured 0.600 alone, 0.561 after the crossing (docs/twin.md#stroke-shape):
  // the earlier film is split once where the tuft first meets it and the
  // rest lies under the new film, so the tuft carries less than when the
  // films were stirred together (0.361).
  EXPECT_GT(c_alone[2], 0.5);
  EXPECT_LT(c_crossed[2], c_alone[2] - 0.02);
}

// The placement offset is split along the planned chord and across it (+:
// the chord's left). Paint laid as the model's own footprint moved 2 mm
// ahead and 1 mm to the right of a slanted stroke reads back as +2 / -1 mm.
TEST(StrokeShape, PlacementOffsetIsSplitAlongAndAcrossTheChord) {
  const planner::BrushModel model;
  const planner::Stroke planned = centred(0.03, 0.6, 2.0);
  const Eigen::Vector2d chord(std::cos(planned.angle), std::sin(planned.angle)), left(-chord.y(), chord.x());
  planner::Stroke moved = planned;
  const Eigen::Vector2d shift = 0.002 * chord - 0.001 * left;
  moved.x += shift.x();
  moved.y += shift.y();
  CoverageMap map{CanvasRaster::with_width(planner::Plan{}.canvas, 512), {}};
  const planner::StrokeRenderer renderer(map.raster, model, planner::RenderOptions{1});
  const Image white(map.raster.width_px, map.raster.height_px);
  const PixelRect all{0, 0, map.raster.width_px, map.raster.height_px};
  const auto coverage_of = [&](const planner::Stroke& s) {
    return paint_alpha(white, renderer.render(std::span(&s, 1), white), all, s.color);
  };
  map.coverage = coverage_of(moved);
  const StrokeShape s = measure_stroke_shape(map, planned, model);
  EXPECT_NEAR(s.offset_along, 0.002, 2e-5);
  EXPECT_NEAR(s.offset_across, -0.001, 2e-5);
  EXPECT_NEAR(s.offset, std::hypot(0.002, 0.001), 2e-5);
  // Unmoved, the paint is where the model puts it.
  map.coverage = coverage_of(planned);
  EXPECT_LT(measure_stroke_shape(map, planned, model).offset, 2e-5);
}

}  // namespace
}  // namespace sfrida::sim::test
