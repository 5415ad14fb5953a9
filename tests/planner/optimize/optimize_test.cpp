// The optimizer: it lowers the loss, keeps every stroke valid, is
// deterministic for a seed whatever the thread count, and follows the
// schedule's palette and ordering rules.
#include <gtest/gtest.h>

#include <memory>
#include <set>

#include "sfrida/core/error.hpp"
#include "sfrida/objective/image_losses.hpp"
#include "sfrida/optimize/optimize.hpp"
#include "sfrida/stroke/palette.hpp"
#include "sfrida/stroke/plan.hpp"

namespace sfrida::planner {
namespace {

// A small target: a warm band over a cool one with a dark disc, at the
// planner raster of `width` px.
Image test_target(const CanvasRaster& r) {
  Image img(r.width_px, r.height_px);
  for (int v = 0; v < r.height_px; ++v)
    for (int u = 0; u < r.width_px; ++u) {
      const bool top = v < r.height_px / 2;
      const double du = u - 0.7 * r.width_px, dv = v - 0.3 * r.height_px;
      Rgb c = top ? Rgb{0.9, 0.5, 0.2} : Rgb{0.1, 0.25, 0.6};
      if (du * du + dv * dv < 0.02 * r.width_px * r.width_px) c = {0.15, 0.1, 0.1};
      img.at(u, v, 0) = c.r;
      img.at(u, v, 1) = c.g;
      img.at(u, v, 2) = c.b;
    }
  return img;
}

double mse(const Image& a, const Image& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) sum += (a.rgb[i] - b.rgb[i]) * (a.rgb[i] - b.rgb[i]);
  return sum / static_cast<double>(a.rgb.size());
}

struct Setup {
  PlanOptions options;
  Objective objective;
  Image background;
  Image target;
};

Setup small_setup(int strokes = 24, int iterations = 40, int width = 64) {
  Setup s;
  s.options.strokes = strokes;
  s.options.iterations = iterations;
  s.options.width_px = width;
  s.options.palette_size = 4;
  s.options.seed = 3;
  const auto raster = CanvasRaster::with_width(s.options.canvas, width);
  s.target = test_target(raster);
  s.options.color_source = s.target;
  s.background = Image(raster.width_px, raster.height_px, Rgb{1, 1, 1});
  s.objective.add(std::make_shared<TargetL2Term>(s.target), 1.0, "test target");
  return s;
}

TEST(Optimize, LowersTheLossAndRecordsTheCurve) {
  auto s = small_setup(150, 40);
  const auto r = optimize_plan(s.objective, s.options, BrushModel{}, s.background);
  ASSERT_GE(r.curve.size(), 3u);
  EXPECT_EQ(r.curve.front().iteration, 0);
  EXPECT_EQ(r.curve.back().iteration, s.options.iterations);
  for (const auto& c : r.curve) ASSERT_EQ(c.terms.size(), 1u);
  EXPECT_LT(r.curve.back().total, 0.7 * r.curve.front().total)
      << r.curve.front().total << " -> " << r.curve.back().total;
  // The first sample is the initial grid, the last the planned image.
  EXPECT_NEAR(r.curve.front().total, mse(r.initial, s.target), 1e-12);
  EXPECT_NEAR(r.curve.back().total, mse(r.planned, s.target), 1e-12);
  EXPECT_EQ(r.plan.strokes.size(), 150u);
  EXPECT_LT(mean_l1(r.planned, s.target), mean_l1(r.initial, s.target));
}

TEST(Optimize, StrokesStayInTheirValidRanges) {
  auto s = small_setup(30, 30);
  s.options.lr_scale = 50.0;  // huge steps: only the projection keeps strokes valid
  const auto r = optimize_plan(s.objective, s.options, BrushModel{}, s.background);
  const double W = s.options.canvas.width, H = s.options.canvas.height;
  for (const auto& st : r.plan.strokes) {
    EXPECT_GE(st.x, 0.0);
    EXPECT_LE(st.x, W);
    EXPECT_GE(st.y, 0.0);
    EXPECT_LE(st.y, H);
    EXPECT_GE(st.length, StrokeLimits::min_length);
    EXPECT_LE(st.length, StrokeLimits::max_length);
    EXPECT_LE(std::abs(st.bend), max_bend_for_length(st.length));
    EXPECT_GE(st.z, StrokeLimits::min_z);
    EXPECT_LE(st.z, StrokeLimits::max_z);
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(st.color[c], 0.0);
      EXPECT_LE(st.color[c], 1.0);
    }
    ASSERT_TRUE(st.palette_index.has_value());
    EXPECT_EQ(st.color, r.plan.palette.at(static_cast<std::size_t>(*st.palette_index)));
  }
  // And the strict plan reader accepts the result.
  EXPECT_NO_THROW(plan_from_json(to_json(r.plan), "optimized"));
}

TEST(Optimize, MaxBendKeepsEveryStrokeWithinIt) {
  auto s = small_setup(30, 30);
  s.options.lr_scale = 5.0;  // large steps, so that bends grow past the cap without it
  const auto free = optimize_plan(s.objective, s.options, BrushModel{}, s.background);
  double largest = 0.0;
  for (const auto& st : free.plan.strokes) largest = std::max(largest, std::abs(st.bend));
  const double cap = 0.5 * largest;  // half of what the strokes take when free
  ASSERT_GT(cap, 1e-4);
  s.options.max_bend = cap;
  const auto capped = optimize_plan(s.objective, s.options, BrushModel{}, s.background);
  int at_cap = 0;
  for (const auto& st : capped.plan.strokes) {
    EXPECT_LE(std::abs(st.bend), cap);
    if (std::abs(st.bend) == cap) ++at_cap;
  }
  EXPECT_GE(at_cap, 1) << "no stroke reached the cap: the test does not exercise it";
  s.options.max_bend = -1e-3;
  EXPECT_THROW(validate(s.options), InputError);
  s.options.max_bend = 0.031;
  EXPECT_THROW(validate(s.options), InputError);
}

TEST(Optimize, IdenticalPlansForOneAndTwoThreads) {
  auto s = small_setup(40, 20, 96);
  s.objective.add(std::make_shared<TargetStructureTerm>(s.target), 0.1, "test target");
  s.options.threads = 1;
  const auto one = optimize_plan(s.objective, s.options, BrushModel{}, s.background);
  s.options.threads = 2;
  const auto two = optimize_plan(s.objective, s.options, BrushModel{}, s.background);
  EXPECT_EQ(to_json(one.plan).dump(), to_json(two.plan).dump());
  EXPECT_TRUE(one.planned == two.planned);
  ASSERT_EQ(one.curve.size(), two.curve.size());
  for (std::size_t i = 0; i < one.curve.size(); ++i) EXPECT_EQ(one.curve[i].total, two.curve[i].total);
}

TEST(Optimize, SeedDecidesThePlan) {
  auto s = small_setup(16, 10);
  const auto a = optimize_plan(s.objective, s.options, BrushModel{}, s.background);
  const auto b = optimize_plan(s.objective, s.options, BrushModel{}, s.background);
  EXPECT_EQ(to_json(a.plan).dump(), to_json(b.plan).dump());
  s.options.seed = 4;
  const auto c = optimize_plan(s.objective, s.options, BrushModel{}, s.background);
  EXPECT_NE(to_json(a.plan).dump(), to_json(c.plan).dump());
  EXPECT_EQ(c.plan.seed, 4u);
}

TEST(Optimize, PaletteHasAtMostKColorsAndTheOrderIsSortedByColor) {
  auto s = small_setup(30, 20);
  const auto r = optimize_plan(s.objective, s.options, BrushModel{}, s.background);
  EXPECT_LE(r.plan.palette.size(), 4u);
  EXPECT_GE(r.plan.palette.size(), 2u);
  for (std::size_t i = 1; i < r.plan.strokes.size(); ++i)
    EXPECT_LE(*r.plan.strokes[i - 1].palette_index, *r.plan.strokes[i].palette_index);
}

TEST(Optimize, FixedPaletteIsUsedAsGiven) {
  auto s = small_setup(20, 12);
  s.options.fixed_palette = {{1, 1, 1}, {0.9, 0.5, 0.2}, {0.1, 0.25, 0.6}};
  const auto r = optimize_plan(s.objective, s.options, BrushModel{}, s.background);
  EXPECT_EQ(r.plan.palette, s.options.fixed_palette);
  std::set<int> used;
  for (const auto& st : r.plan.strokes) used.insert(*st.palette_index);
  EXPECT_GE(used.size(), 2u);
}

TEST(Optimize, ZeroIterationsGivesTheSnappedInitialGrid) {
  auto s = small_setup(9, 0);
  const auto r = optimize_plan(s.objective, s.options, BrushModel{}, s.background);
  ASSERT_EQ(r.curve.size(), 2u);
  EXPECT_EQ(r.curve.back().iteration, 0);
  EXPECT_EQ(r.plan.strokes.size(), 9u);
  for (const auto& st : r.plan.strokes) EXPECT_TRUE(st.palette_index.has_value());
}

TEST(Optimize, ReplanKeepsTheStrokesAlreadyPainted) {
  auto s = small_setup(20, 10);
  const auto first = optimize_plan(s.objective, s.options, BrushModel{}, s.background);
  const auto r = replan_remaining(s.objective, first.plan, 8, 10, s.options, BrushModel{}, first.planned);
  ASSERT_EQ(r.plan.strokes.size(), first.plan.strokes.size());
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(r.plan.strokes[i], first.plan.strokes[i]);
  EXPECT_EQ(r.plan.palette, first.plan.palette);  // the wells are mixed already
  EXPECT_THROW(replan_remaining(s.objective, first.plan, 20, 10, s.options, BrushModel{}, first.planned),
               InputError);
}

TEST(Optimize, RejectsBadOptions) {
  auto s = small_setup();
  auto bad = [&](auto change) {
    PlanOptions o = s.options;
    change(o);
    return o;
  };
  EXPECT_THROW(validate(bad([](PlanOptions& o) { o.strokes = 0; })), InputError);
  EXPECT_THROW(validate(bad([](PlanOptions& o) { o.strokes = 5001; })), InputError);
  EXPECT_THROW(validate(bad([](PlanOptions& o) { o.iterations = -1; })), InputError);
  EXPECT_THROW(validate(bad([](PlanOptions& o) { o.width_px = 8; })), InputError);
  EXPECT_THROW(validate(bad([](PlanOptions& o) { o.palette_size = 0; })), InputError);
  EXPECT_THROW(validate(bad([](PlanOptions& o) { o.lr_scale = -1.0; })), InputError);
  EXPECT_NO_THROW(validate(s.options));
  // A background of the wrong size, and no objective at all.
  EXPECT_THROW(optimize_plan(s.objective, s.options, BrushModel{}, Image(10, 10)), InputError);
  EXPECT_THROW(optimize_plan(Objective{}, s.options, BrushModel{}, s.background), InputError);
}

}  // namespace
}  // namespace sfrida::planner
