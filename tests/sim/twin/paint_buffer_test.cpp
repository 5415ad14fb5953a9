// The paint buffer's dry layer and its checkpoint (docs/twin.md#paint-model,
// docs/reliability.md#checkpoint-size).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <sstream>

#include "sfrida/core/image.hpp"
#include "sfrida/twin/checkpoint.hpp"
#include "sfrida/twin/paint_buffer.hpp"
#include "sfrida/twin/paint_load.hpp"

namespace sfrida::sim {
namespace {

// Covers the default canvas (texel size and hiding of PaintParams) with
// `layers` coats of 400 rectangular "strokes" each, every texel's film
// jittered like a bristle's, so that each texel holds its own colour. Every
// layer dries before the next, as a painting's strokes do.
// A ground with dark patches, as the twin's canvas has its corner markers.
Image patchy_ground(int width, int height) {
  Image g(width, height);
  for (std::size_t k = 0; k < g.rgb.size(); ++k) g.rgb[k] = (k / 3) % 97 < 40 ? 0.1 : 1.0;
  return g;
}

PaintBuffer fresh_buffer() {
  const PaintParams defaults;
  PaintBuffer paint(CanvasSize{}, defaults.texel_size, defaults.hiding);
  paint.set_ground(patchy_ground(paint.width(), paint.height()));
  return paint;
}

PaintBuffer painted_everywhere(int layers) {
  PaintBuffer paint = fresh_buffer();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double now = 0.0;
  for (int layer = 0; layer < layers; ++layer) {
    for (int s = 0; s < 400; ++s) {
      const int u0 = static_cast<int>(unit(rng) * paint.width()), v0 = static_cast<int>(unit(rng) * paint.height());
      const int w = 40 + static_cast<int>(unit(rng) * 160), h = 20 + static_cast<int>(unit(rng) * 60);
      const KsColor ks = ks_from_rgb({unit(rng), unit(rng), unit(rng)});
      for (int v = v0; v < std::min(v0 + h, paint.height()); ++v)
        for (int u = u0; u < std::min(u0 + w, paint.width()); ++u)
          paint.set_wet(u, v, 0.2 + 0.8 * unit(rng), ks, now);
    }
    // The run shows the wet paint (texture, video) before it dries: what a
    // resumed run shows afresh must be what this incremental view shows.
    (void)paint.shown_rgb8();
    now += 1.0;
    paint.dry(now);
  }
  return paint;
}

std::string saved(const PaintBuffer& paint) {
  std::ostringstream out;
  paint.save(out);
  return out.str();
}

TEST(PaintBuffer, CheckpointOfAWholePaintedCanvasIsAtMostTenMegabytes) {
  PaintBuffer paint = painted_everywhere(3);
  int bare = 0;
  for (int v = 0; v < paint.height(); ++v)
    for (int u = 0; u < paint.width(); ++u) bare += paint.coverage(u, v) < 0.1 ? 1 : 0;
  // The strokes cover the canvas: few texels are left bare (measured 1.69 %).
  EXPECT_LT(bare, paint.width() * paint.height() / 20);
  const std::string state = saved(paint);
  EXPECT_EQ(state.size(), paint.saved_size());
  const std::string file = encode_checkpoint({"", 0, state});
  std::printf("bare texels %.2f %%, checkpoint of the paint buffer %zu bytes\n",
              100.0 * bare / (paint.width() * paint.height()), file.size());
  // docs/reliability.md#checkpoint-size: measured 8,041,584 bytes with per-texel
  // random films (the worst case for compression); a double-precision dry
  // layer gave 30,692,830 bytes for the same canvas.
  EXPECT_LE(file.size(), 10'000'000u);
}

TEST(PaintBuffer, SaveAndLoadRoundTripExactly) {
  PaintBuffer paint = painted_everywhere(2);
  PaintBuffer copy = fresh_buffer();
  std::istringstream in(saved(paint));
  copy.load(in);
  EXPECT_EQ(saved(copy), saved(paint));
  // The views the run kept up to date as it painted and dried are the ones
  // the loaded copy computes afresh (a resumed run's photos and canvas.png).
  EXPECT_EQ(copy.rgb8(), paint.rgb8());
  EXPECT_EQ(copy.shown_rgb8(), paint.shown_rgb8());
  EXPECT_DOUBLE_EQ(copy.total_volume(), paint.total_volume());
}

// The dry layer is 16-bit fixed point: what it shows is within half a step of
// the double-precision "over" compositing, far below the 8-bit sRGB it is shown in.
TEST(PaintBuffer, FixedPointDryLayerMatchesOverCompositing) {
  const PaintParams defaults;
  PaintBuffer paint(CanvasSize{}, defaults.texel_size, defaults.hiding);
  const KsColor red = ks_from_rgb({0.8, 0.1, 0.1}), blue = ks_from_rgb({0.1, 0.2, 0.7});
  paint.set_wet(5, 5, 0.3, red, 0.0);
  paint.dry(1.0);
  paint.set_wet(5, 5, 0.4, blue, 2.0);
  paint.dry(3.0);
  const double o1 = 1.0 - std::exp(-defaults.hiding * 0.3), o2 = 1.0 - std::exp(-defaults.hiding * 0.4);
  EXPECT_NEAR(paint.coverage(5, 5), o2 + (1.0 - o2) * o1, 2.0 / 65535.0);
  EXPECT_NEAR(paint.amount(5, 5), 0.7, 1.0 / 1024.0);
  EXPECT_EQ(paint.coverage(6, 5), 0.0);
}

}  // namespace
}  // namespace sfrida::sim
