// PaintThread against the same steps applied in line, with settles and
// segment restarts at random moments: the paint, the load and every
// segment's sums come out with the same bits.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include "sfrida/twin/paint_deposition.hpp"
#include "sfrida/twin/paint_thread.hpp"

namespace sfrida::sim {
namespace {

constexpr int kBristles = 16;

/// A tuft sweeping across the canvas in arcs, dipping into well 0 and the
/// water now and then: every kind of step the twin gives.
TuftContacts contacts_at(int step) {
  TuftContacts c;
  c.clear(kBristles);
  const int phase = step % 700;
  if (phase >= 650 && phase < 670) {
    std::fill(c.in_well.begin(), c.in_well.end(), 0);
    return c;
  }
  if (phase >= 680) {
    std::fill(c.in_water.begin(), c.in_water.end(), static_cast<char>(step % 3 == 0));
    return c;
  }
  if (phase >= 600) return c;  // in the air
  const double t = phase / 600.0;
  const Eigen::Vector2d centre(0.03 + 0.19 * t, 0.05 + 0.1 * (step / 700 % 3) + 0.01 * std::sin(9.0 * t));
  for (int k = 0; k < kBristles; ++k) {
    if ((k + step / 50) % 5 == 0) continue;  // not every bristle touches every step
    const double a = 2.399963 * k, r = 0.0025 * std::sqrt((k + 0.5) / kBristles) * (1.0 + 0.5 * t);
    const Eigen::Vector2d p = centre + r * Eigen::Vector2d(std::cos(a), std::sin(a));
    const double f = 0.05 + 0.01 * (k % 4);
    c.f_canvas[static_cast<std::size_t>(k)] = f;
    c.p_canvas[static_cast<std::size_t>(k)] = f * p;
    c.touch_points.push_back(p);
  }
  return c;
}

std::vector<KsColor> well_colors() { return std::vector<KsColor>(1, ks_from_rgb({0.8, 0.2, 0.1})); }

struct PaintedCanvas {
  PaintParams params;
  PaintBuffer paint{CanvasSize{}, 0.0005, params.hiding};
  BrushLoad load{kBristles, 2e-3, params};  // the twin's brush holds about this [coat·m²]
  PaintDeposition deposition{paint, load, params, well_colors(), 0.0007};
  PaintedCanvas() {
    for (int k = 0; k < kBristles; ++k) load.reload(k, ks_from_rgb({0.1, 0.3, 0.8}), 10.0);
  }
  std::string saved() const {
    std::ostringstream out;
    paint.save(out);
    load.save(out);
    return out.str();
  }
};

bool same(const SegmentPaint& a, const SegmentPaint& b) {
  return a.contact_steps == b.contact_steps && a.max_force == b.max_force && a.deposited == b.deposited &&
         a.picked_up == b.picked_up;
}

TEST(PaintThread, RandomSettlesGiveTheBitsOfThePaintInLine) {
  constexpr int kSteps = 6000;
  constexpr double h = 0.002;
  PaintedCanvas in_line, threaded;
  PaintThread thread(threaded.deposition);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> gap(1, 400);
  int next_settle = gap(rng), next_segment = 3 * gap(rng);
  SegmentPaint expected;
  double pass_start = 0.0;
  int settles = 0, segments = 0, mismatched = 0;
  double picked_up = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    const double now = (k + 1) * h;
    const TuftContacts c = contacts_at(k);
    in_line.deposition.step(c, h, now, pass_start, expected);
    thread.push(c, h, now, pass_start);
    if (k == next_settle || k == next_segment) {
      mismatched += !same(thread.settle(), expected);
      ++settles;
      next_settle = k + gap(rng);
    }
    if (k == next_segment) {
      // A new segment: both sum from zero, and a later pass starts.
      thread.restart();
      picked_up += expected.picked_up;
      expected = {};
      pass_start = now;
      next_segment = k + 3 * gap(rng);
      ++segments;
    }
  }
  mismatched += !same(thread.settle(), expected);
  EXPECT_EQ(mismatched, 0);
  EXPECT_GT(settles, 20);
  EXPECT_GT(segments, 5);
  EXPECT_TRUE(threaded.saved() == in_line.saved());
  // The steps did lay paint, and the arcs over wet paint picked some up.
  EXPECT_GT(in_line.paint.total_volume(), 0.0);
  EXPECT_GT(picked_up + expected.picked_up, 0.0);
}

}  // namespace
}  // namespace sfrida::sim
