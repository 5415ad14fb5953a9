// The forward stroke model: where a stroke paints, how wide, how opaque, its
// color, compositing order, culling, and thread-count determinism.
#include "sfrida/stroke/render.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>


namespace sfrida::planner {
namespace {

const CanvasRaster kRaster = CanvasRaster::with_width(CanvasSize{}, 256);

/// A flat brush: full opacity, no depletion, so alpha = edge profile only.
BrushModel flat_brush() {
  BrushModel m;
  m.opacity = 1.0;
  m.depletion = 0.0;
  return m;
}

/// Alpha of a black stroke on white, per pixel.
std::vector<double> alpha_map(const BrushModel& m, const Stroke& s) {
  Stroke black = s;
  black.color = {0.0, 0.0, 0.0};
  const StrokeRenderer r(kRaster, m);
  const Image img = r.render(std::span<const Stroke>(&black, 1), Image(kRaster.width_px, kRaster.height_px));
  std::vector<double> a(static_cast<std::size_t>(img.width) * img.height);
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) a[static_cast<std::size_t>(v) * img.width + u] = 1.0 - img.at(u, v, 0);
  return a;
}

double alpha_at(const std::vector<double>& a, const Eigen::Vector2d& p_C) {
  const Eigen::Vector2d uv = kRaster.to_pixel(p_C);
  const int u = static_cast<int>(std::floor(uv.x())), v = static_cast<int>(std::floor(uv.y()));
  return a[static_cast<std::size_t>(v) * kRaster.width_px + u];
}

Stroke random_stroke(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Stroke s;
  s.x = 0.254 * U(rng);
  s.y = 0.2032 * U(rng);
  s.angle = std::numbers::pi * (2.0 * U(rng) - 1.0);
  s.length = 0.005 + 0.045 * U(rng);
  s.bend = max_bend_for_length(s.length) * (2.0 * U(rng) - 1.0);
  s.z = 0.1 + 0.89 * U(rng);
  s.color = {U(rng), U(rng), U(rng)};
  return s;
}

TEST(Render, SingleStrokePaintsAlongItsCentreline) {
  const Stroke s{.x = 0.06, .y = 0.07, .angle = 0.6, .length = 0.08, .bend = 0.02, .z = 0.6};
  const auto a = alpha_map(flat_brush(), s);
  // On the centreline (away from the thin ends) the stroke covers the pixel.
  for (double t = 0.1; t <= 0.9; t += 0.05) EXPECT_GT(alpha_at(a, centerline_point(s, t)), 0.9) << t;
  // Nothing is painted further than half the widest footprint (+1 px) from it.
  const auto line = sample_centerline(s, 400);
  const double reach = 0.5 * BrushModel{}.width_max * kRaster.scale() + 1.0;
  double sum = 0.0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int v = 0; v < kRaster.height_px; ++v)
    for (int u = 0; u < kRaster.width_px; ++u) {
      const double al = a[static_cast<std::size_t>(v) * kRaster.width_px + u];
      if (al < 0.01) continue;
      const Eigen::Vector2d q(u + 0.5, v + 0.5);
      double dmin = 1e9;
      for (const auto& p : line) dmin = std::min(dmin, (kRaster.to_pixel(p) - q).norm());
      EXPECT_LT(dmin, reach) << u << "," << v;
      sum += al;
      centroid += al * q;
    }
  // A straight stroke's alpha centroid is its midpoint (symmetric press profile).
  const Stroke straight{.x = 0.06, .y = 0.07, .angle = 0.6, .length = 0.08, .bend = 0.0, .z = 0.6};
  const auto b = alpha_map(flat_brush(), straight);
  sum = 0.0;
  centroid.setZero();
  for (int v = 0; v < kRaster.height_px; ++v)
    for (int u = 0; u < kRaster.width_px; ++u) {
      const double al = b[static_cast<std::size_t>(v) * kRaster.width_px + u];
      sum += al;
      centroid += al * Eigen::Vector2d(u + 0.5, v + 0.5);
    }
  centroid /= sum;
  EXPECT_LT((centroid - kRaster.to_pixel(centerline_point(straight, 0.5))).norm(), 0.1);
}

TEST(Render, WidthGrowsWithPressDepthAsTheModelSays) {
  const BrushModel m = flat_brush();
  double previous = 0.0;
  for (double z : {0.2, 0.4, 0.6, 0.8, 0.99}) {
    // Horizontal stroke; count the column at its middle where alpha > 1/2,
    // i.e. where the distance to the centreline is below half the width.
    const Stroke s{.x = 0.05, .y = 0.1016, .angle = 0.0, .length = 0.12, .z = z};
    const auto a = alpha_map(m, s);
    const int u = static_cast<int>(kRaster.to_pixel(centerline_point(s, 0.5)).x());
    int covered = 0;
    for (int v = 0; v < kRaster.height_px; ++v) covered += a[static_cast<std::size_t>(v) * kRaster.width_px + u] > 0.5;
    const double expected = m.width_at(z) * kRaster.scale();
    EXPECT_NEAR(covered, expected, 1.0) << z;
    EXPECT_GT(covered, previous) << z;
    previous = covered;
  }
}

TEST(Render, OpacityAndDepletion) {
  BrushModel m;
  m.opacity = 0.6;
  m.depletion = 10.0;
  m.width_max = 0.012;
  const Stroke s{.x = 0.03, .y = 0.1, .angle = 0.0, .length = 0.09, .z = 0.9};
  const auto a = alpha_map(m, s);
  // In the middle third (constant press) alpha = opacity * exp(-depletion * s).
  for (double t : {0.4, 0.5, 0.6}) {
    const Eigen::Vector2d uv = kRaster.to_pixel(centerline_point(s, t));
    const Eigen::Vector2d centre(std::floor(uv.x()) + 0.5, std::floor(uv.y()) + 0.5);
    const double arc = (kRaster.to_canvas(centre).x() - s.x);  // straight stroke along +x
    EXPECT_NEAR(alpha_at(a, centerline_point(s, t)), 0.6 * std::exp(-10.0 * arc), 1e-4) << t;
  }
  EXPECT_LT(alpha_at(a, centerline_point(s, 0.6)), alpha_at(a, centerline_point(s, 0.4)));
}

TEST(Render, PaintsTheStrokeColor) {
  const Rgb c{0.8, 0.3, 0.1};
  const Stroke s{.x = 0.1, .y = 0.1, .angle = 1.0, .length = 0.05, .z = 0.8, .color = c};
  const StrokeRenderer r(kRaster, flat_brush());
  const Image bg(kRaster.width_px, kRaster.height_px, Rgb{0.2, 0.9, 0.5});
  const Image img = r.render(std::span<const Stroke>(&s, 1), bg);
  const Eigen::Vector2d uv = kRaster.to_pixel(centerline_point(s, 0.5));
  const Rgb p = img.pixel(static_cast<int>(uv.x()), static_cast<int>(uv.y()));
  EXPECT_NEAR(p.r, c.r, 1e-3);
  EXPECT_NEAR(p.g, c.g, 1e-3);
  EXPECT_NEAR(p.b, c.b, 1e-3);
  // Far from the stroke, the background is untouched, bit for bit.
  EXPECT_EQ(img.pixel(5, 5), bg.pixel(5, 5));
}

TEST(Render, CompositesInPlanOrder) {
  const BrushModel m;  // default brush: partial opacity, depletion
  Stroke a{.x = 0.08, .y = 0.1, .angle = 0.0, .length = 0.06, .z = 0.7, .color = {0.9, 0.1, 0.1}};
  Stroke b{.x = 0.11, .y = 0.07, .angle = std::numbers::pi / 2, .length = 0.06, .z = 0.5, .color = {0.1, 0.1, 0.9}};
  const auto aa = alpha_map(m, a), ab = alpha_map(m, b);
  const StrokeRenderer r(kRaster, m);
  const Image bg(kRaster.width_px, kRaster.height_px, Rgb{0.5, 0.6, 0.7});
  const std::vector<Stroke> ab_order{a, b}, ba_order{b, a};
  const Image i_ab = r.render(ab_order, bg), i_ba = r.render(ba_order, bg);
  int overlap = 0;
  for (int v = 0; v < kRaster.height_px; ++v)
    for (int u = 0; u < kRaster.width_px; ++u) {
      const std::size_t p = static_cast<std::size_t>(v) * kRaster.width_px + u;
      for (int c = 0; c < 3; ++c) {
        // C <- C (1 - a) + a color, first a then b, and the other way round.
        const double first_a = (bg.at(u, v, c) * (1 - aa[p]) + aa[p] * a.color[c]) * (1 - ab[p]) + ab[p] * b.color[c];
        const double first_b = (bg.at(u, v, c) * (1 - ab[p]) + ab[p] * b.color[c]) * (1 - aa[p]) + aa[p] * a.color[c];
        EXPECT_NEAR(i_ab.at(u, v, c), first_a, 1e-12);
        EXPECT_NEAR(i_ba.at(u, v, c), first_b, 1e-12);
      }
      overlap += aa[p] > 0.5 && ab[p] > 0.5;
    }
  ASSERT_GT(overlap, 10);
  // Where both cover, the later stroke's color dominates.
  const Eigen::Vector2d x = kRaster.to_pixel(Eigen::Vector2d(0.11, 0.1));
  const int u = static_cast<int>(x.x()), v = static_cast<int>(x.y());
  EXPECT_GT(i_ab.at(u, v, 2), i_ab.at(u, v, 0));
  EXPECT_GT(i_ba.at(u, v, 0), i_ba.at(u, v, 2));
}

TEST(Render, StrokesOffTheCanvasChangeNothing) {
  const Image bg(kRaster.width_px, kRaster.height_px, Rgb{0.3, 0.4, 0.5});
  const std::vector<Stroke> off{
      Stroke{.x = -0.2, .y = 0.1, .angle = 0.0, .length = 0.05, .z = 0.9},
      Stroke{.x = 0.1, .y = 0.5, .angle = 1.0, .length = 0.1, .bend = 0.03, .z = 0.9},
      Stroke{.x = 0.4, .y = -0.3, .angle = 2.0, .length = 0.02, .z = 0.5},
      // Pointing away from the canvas, starting 1 cm outside its left edge.
      Stroke{.x = -0.01, .y = 0.1, .angle = std::numbers::pi, .length = 0.05, .z = 0.99},
  };
  StrokeRenderer r(kRaster, BrushModel{});
  const Image& img = r.forward(off, bg);
  EXPECT_EQ(img, bg);
  const std::vector<double> ones(bg.rgb.size(), 1.0);
  for (const auto& g : r.backward(ones)) EXPECT_EQ(g, StrokeGradient{});
  // An off-canvas stroke among others leaves their result bit for bit unchanged.
  std::mt19937_64 rng(5);
  std::vector<Stroke> some;
  for (int i = 0; i < 20; ++i) some.push_back(random_stroke(rng));
  std::vector<Stroke> with_off = some;
  with_off.insert(with_off.begin() + 7, off[0]);
  EXPECT_EQ(r.render(some, bg), r.render(with_off, bg));
}

TEST(Render, ImageAndGradientsDoNotDependOnTheThreadCount) {
  std::mt19937_64 rng(42);
  std::vector<Stroke> strokes;
  for (int i = 0; i < 120; ++i) strokes.push_back(random_stroke(rng));
  const Image bg(kRaster.width_px, kRaster.height_px);
  std::vector<double> w(bg.rgb.size());
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (double& v : w) v = U(rng);
  std::vector<Image> images;
  std::vector<std::vector<StrokeGradient>> grads;
  for (int threads : {1, 2, 3}) {
    StrokeRenderer r(kRaster, BrushModel{}, RenderOptions{.threads = threads});
    images.push_back(r.forward(strokes, bg));
    grads.push_back(r.backward(w));
    EXPECT_EQ(r.render(strokes, bg), images.back()) << threads;
  }
  for (std::size_t i = 1; i < images.size(); ++i) {
    EXPECT_TRUE(images[i].rgb == images[0].rgb) << i;  // exact doubles
    EXPECT_TRUE(grads[i] == grads[0]) << i;
  }
  // Repeated passes of one renderer (reused tape) give the same bytes too.
  StrokeRenderer r(kRaster, BrushModel{}, RenderOptions{.threads = 2});
  (void)r.forward(std::span<const Stroke>(strokes).first(30), bg);
  (void)r.backward(w);
  EXPECT_TRUE(r.forward(strokes, bg).rgb == images[0].rgb);
  EXPECT_TRUE(r.backward(w) == grads[0]);
}

TEST(Render, TheVectorAndTheScalarFormsGiveTheSameBits) {
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "this CPU has no AVX2: only the scalar form runs";
  std::mt19937_64 rng(7);
  std::vector<Stroke> strokes;
  for (int i = 0; i < 150; ++i) strokes.push_back(random_stroke(rng));
  Image bg(kRaster.width_px, kRaster.height_px);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (double& v : bg.rgb) v = 0.5 + 0.5 * U(rng);
  std::vector<double> w(bg.rgb.size());
  for (double& v : w) v = U(rng);
  // The default model and one with every width-profile term on.
  BrushModel shaped;
  shaped.depletion = 9.0;
  shaped.start_offset = 0.001;
  shaped.start_depth = 0.3;
  shaped.end_depth = 0.5;
  shaped.depth_lead = 0.002;
  shaped.touchdown_width = 0.6;
  shaped.liftoff_width = 1.2;
  shaped.trail_length = 0.004;
  for (const BrushModel& model : {BrushModel{}, shaped}) {
    StrokeRenderer vec(kRaster, model, RenderOptions{.threads = 1, .simd = true});
    StrokeRenderer sca(kRaster, model, RenderOptions{.threads = 1, .simd = false});
    const Image a = vec.forward(strokes, bg), b = sca.forward(strokes, bg);
    EXPECT_TRUE(a.rgb == b.rgb);  // exact doubles
    EXPECT_FALSE(a.rgb == bg.rgb);  // and the strokes did paint
    EXPECT_TRUE(vec.backward(w) == sca.backward(w));
    EXPECT_TRUE(vec.render(strokes, bg).rgb == a.rgb);
  }
}

TEST(Render, RejectsMismatchedSizes) {
  StrokeRenderer r(kRaster, BrushModel{});
  const std::vector<Stroke> none;
  EXPECT_THROW((void)r.backward(std::vector<double>(3)), std::logic_error);
  EXPECT_THROW((void)r.forward(none, Image(10, 10)), std::invalid_argument);
  (void)r.forward(none, Image(kRaster.width_px, kRaster.height_px));
  EXPECT_THROW((void)r.backward(std::vector<double>(3)), std::invalid_argument);
}

}  // namespace
}  // namespace sfrida::planner
