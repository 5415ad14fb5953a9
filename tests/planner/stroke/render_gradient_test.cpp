// The renderer's backward pass against central finite differences, for every
// stroke parameter, on random and on overlapping strokes, with two brush models.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "sfrida/stroke/render.hpp"

namespace sfrida::planner {
namespace {

constexpr int kParams = 9;
const std::array<const char*, kParams> kNames{"x", "y", "angle", "length", "bend", "z", "r", "g", "b"};
// Central-difference steps: metres, radians, unitless. They move the
// footprint by about 1e-6 px. The footprint is piecewise smooth (a polyline,
// a piecewise-linear arc length, clamps, a maximum over segments): its kinks
// have measure zero, and steps this small make straddling one unlikely.
// The loss difference is summed pixel by pixel (exact zeros off the
// footprint), which keeps the rounding error far below the tolerance.
const std::array<double, kParams> kSteps{2e-9, 2e-9, 2e-8, 2e-9, 2e-9, 1e-7, 1e-6, 1e-6, 1e-6};

double& param(Stroke& s, int p) {
  switch (p) {
    case 0: return s.x;
    case 1: return s.y;
    case 2: return s.angle;
    case 3: return s.length;
    case 4: return s.bend;
    case 5: return s.z;
    case 6: return s.color.r;
    case 7: return s.color.g;
    default: return s.color.b;
  }
}

double grad_of(const StrokeGradient& g, int p) {
  switch (p) {
    case 0: return g.x;
    case 1: return g.y;
    case 2: return g.angle;
    case 3: return g.length;
    case 4: return g.bend;
    case 5: return g.z;
    case 6: return g.color.r;
    case 7: return g.color.g;
    default: return g.color.b;
  }
}

std::string describe(const Stroke& s) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "{x %.17g, y %.17g, angle %.17g, length %.17g, bend %.17g, z %.17g, rgb %.17g %.17g %.17g}",
                s.x, s.y, s.angle, s.length, s.bend, s.z, s.color.r, s.color.g, s.color.b);
  return buf;
}

Stroke random_stroke(std::mt19937_64& rng, double cx, double cy, double spread) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Stroke s;
  s.x = cx + spread * (2.0 * U(rng) - 1.0);
  s.y = cy + spread * (2.0 * U(rng) - 1.0);
  s.angle = std::numbers::pi * (2.0 * U(rng) - 1.0);
  s.length = 0.005 + 0.045 * U(rng);
  s.bend = 0.8 * max_bend_for_length(s.length) * (2.0 * U(rng) - 1.0);
  s.z = 0.15 + 0.8 * U(rng);
  s.color = {0.05 + 0.9 * U(rng), 0.05 + 0.9 * U(rng), 0.05 + 0.9 * U(rng)};
  return s;
}

Image random_background(const CanvasRaster& r, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.2, 1.0);
  Image img(r.width_px, r.height_px);
  for (double& c : img.rgb) c = U(rng);
  return img;
}

/// Checks backward() against central differences of L = sum_i w_i image_i.
/// A gradient is "tiny" when both values are below 1e-4 times the largest
/// |gradient| of that parameter over the case's strokes; tiny ones must agree
/// to 1e-3 of that largest value, the others to a relative error of 1e-3.
void check_gradients(const BrushModel& model, const std::vector<Stroke>& strokes, std::uint64_t seed, int width) {
  const CanvasRaster raster = CanvasRaster::with_width(CanvasSize{}, width);
  std::mt19937_64 rng(seed);
  const Image background = random_background(raster, rng);
  std::vector<double> w(background.rgb.size());
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (double& v : w) v = U(rng);

  StrokeRenderer renderer(raster, model, RenderOptions{.threads = 2});
  (void)renderer.forward(strokes, background);
  const std::vector<StrokeGradient> analytic = renderer.backward(w);
  // (L(p + h) - L(p - h)) / 2h with L = sum_i w_i image_i.
  auto central = [&](const std::vector<Stroke>& plus, const std::vector<Stroke>& minus, double h) {
    const Image ip = renderer.render(plus, background), im = renderer.render(minus, background);
    double dL = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) dL += w[i] * (ip.rgb[i] - im.rgb[i]);
    return dL / (2.0 * h);
  };
  ASSERT_EQ(analytic.size(), strokes.size());

  std::array<std::vector<double>, kParams> fd, an;
  for (std::size_t i = 0; i < strokes.size(); ++i)
    for (int p = 0; p < kParams; ++p) {
      std::vector<Stroke> plus = strokes, minus = strokes;
      param(plus[i], p) += kSteps[p];
      param(minus[i], p) -= kSteps[p];
      fd[p].push_back(central(plus, minus, kSteps[p]));
      an[p].push_back(grad_of(analytic[i], p));
    }
  int checked = 0;
  for (int p = 0; p < kParams; ++p) {
    double largest = 0.0;
    for (double v : an[p]) largest = std::max(largest, std::abs(v));
    ASSERT_GT(largest, 0.0) << kNames[p] << ": no stroke has a gradient";
    const double tiny = 1e-4 * largest;
    for (std::size_t i = 0; i < strokes.size(); ++i) {
      const double a = an[p][i], f = fd[p][i];
      const double mag = std::max(std::abs(a), std::abs(f));
      if (mag < tiny) {
        EXPECT_LE(std::abs(a - f), 1e-3 * largest) << kNames[p] << " of stroke " << i << " " << describe(strokes[i]);
      } else {
        ++checked;
        EXPECT_LE(std::abs(a - f), 1e-3 * mag) << kNames[p] << " of stroke " << i << ": analytic " << a << ", fd " << f
                                               << " " << describe(strokes[i]);
      }
    }
  }
  // Most gradients are not tiny: the test really checks them.
  EXPECT_GE(checked, static_cast<int>(kParams * strokes.size() * 3 / 4));
}

BrushModel soft_brush() {
  // Every model parameter away from its neutral value.
  BrushModel m;
  m.width_min = 0.002;
  m.width_max = 0.008;
  m.width_gamma = 1.7;
  m.edge_softness = 0.0012;
  m.opacity = 0.8;
  m.depletion = 25.0;
  m.length_gain = 1.1;
  m.length_offset = 0.002;
  m.bend_gain = 0.8;
  m.start_offset = -0.0015;
  m.start_depth = 0.45;
  m.end_depth = 0.1;
  m.depth_lead = 0.004;
  m.touchdown_width = 1.4;
  m.touchdown_length = 0.004;
  m.liftoff_width = 0.6;
  m.liftoff_length = 0.006;
  m.trail_length = 0.006;
  return m;
}

TEST(RenderGradient, RandomStrokesDefaultBrush) {
  std::mt19937_64 rng(11);
  std::vector<Stroke> strokes;
  for (int i = 0; i < 6; ++i) strokes.push_back(random_stroke(rng, 0.127, 0.1016, 0.08));
  check_gradients(BrushModel{}, strokes, 101, 128);
}

TEST(RenderGradient, RandomStrokesSoftBrush) {
  std::mt19937_64 rng(12);
  std::vector<Stroke> strokes;
  for (int i = 0; i < 6; ++i) strokes.push_back(random_stroke(rng, 0.127, 0.1016, 0.08));
  check_gradients(soft_brush(), strokes, 102, 128);
}

/// Short, strongly bent, deep strokes: where the off-tracking moves the
/// centreline and the radius most (docs/stroke_model.md, step 1).
std::vector<Stroke> short_bent_strokes(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<Stroke> strokes;
  for (int i = 0; i < 6; ++i) {
    Stroke s = random_stroke(rng, 0.127, 0.1016, 0.07);
    s.length = 0.01 + 0.015 * U(rng);
    s.bend = (i % 2 == 0 ? 1.0 : -1.0) * (0.3 + 0.5 * U(rng)) * max_bend_for_length(s.length);
    s.z = 0.45 + 0.5 * U(rng);
    strokes.push_back(s);
  }
  return strokes;
}

TEST(RenderGradient, OffTrackingInwardsAndOutwards) {
  for (const double trail : {0.007, -0.009}) {
    BrushModel m = soft_brush();
    m.trail_length = trail;
    check_gradients(m, short_bent_strokes(trail > 0 ? 21 : 22), trail > 0 ? 106 : 107, 160);
  }
}

TEST(RenderGradient, OffTrackingBeyondItsBendLimit) {
  // Bends of 3-20 mm against an 8 mm limit: some strokes follow the drag,
  // the others keep the limit's.
  BrushModel m = soft_brush();
  m.trail_length = 0.007;
  m.trail_bend_limit = 0.008;
  auto strokes = short_bent_strokes(23);
  int beyond = 0;
  for (const Stroke& s : strokes) beyond += std::abs(s.bend) >= m.trail_bend_limit ? 1 : 0;
  ASSERT_GE(beyond, 1);
  ASSERT_LT(beyond, static_cast<int>(strokes.size()));
  std::printf("%d of %zu strokes beyond the bend limit\n", beyond, strokes.size());
  check_gradients(m, strokes, 108, 160);
}

TEST(RenderGradient, OverlappingStrokes) {
  // Eight strokes started within 1 cm of one point: each covers the others.
  std::mt19937_64 rng(13);
  std::vector<Stroke> strokes;
  for (int i = 0; i < 8; ++i) strokes.push_back(random_stroke(rng, 0.12, 0.1, 0.01));
  check_gradients(BrushModel{}, strokes, 103, 160);
  check_gradients(soft_brush(), strokes, 104, 160);
}

TEST(RenderGradient, StrokesCrossingTheCanvasEdge) {
  // Half on, half off: the clipped footprint keeps a correct gradient.
  std::vector<Stroke> strokes{
      Stroke{.x = 0.005, .y = 0.1, .angle = 3.0, .length = 0.03, .bend = 0.01, .z = 0.7, .color = {0.2, 0.5, 0.9}},
      Stroke{.x = 0.2, .y = 0.2, .angle = 1.2, .length = 0.04, .bend = -0.01, .z = 0.4, .color = {0.9, 0.1, 0.3}},
      Stroke{.x = 0.1, .y = 0.002, .angle = -0.3, .length = 0.02, .bend = 0.015, .z = 0.9, .color = {0.1, 0.8, 0.2}},
  };
  check_gradients(BrushModel{}, strokes, 105, 128);
}

}  // namespace
}  // namespace sfrida::planner
