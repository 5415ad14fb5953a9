#include "sfrida/core/image.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace sfrida {
namespace {

TEST(Image, TilesCellsInRowsWithAWhiteGap) {
  const Image red(2, 1, {1.0, 0.0, 0.0}), blue(2, 1, {0.0, 0.0, 1.0}), green(2, 1, {0.0, 1.0, 0.0});
  const Image* cells[] = {&red, &blue, &green};
  const Image t = tile_images(cells, 2, 1);
  ASSERT_EQ(t.width, 5);   // two cells of 2 and a 1 px gap
  ASSERT_EQ(t.height, 3);  // two rows of 1 and a gap
  auto px = [&](int u, int v) { return Rgb{t.rgb[3 * (v * t.width + u)], t.rgb[3 * (v * t.width + u) + 1], t.rgb[3 * (v * t.width + u) + 2]}; };
  EXPECT_EQ(px(1, 0), (Rgb{1.0, 0.0, 0.0}));
  EXPECT_EQ(px(2, 0), (Rgb{1.0, 1.0, 1.0}));  // the gap
  EXPECT_EQ(px(3, 0), (Rgb{0.0, 0.0, 1.0}));
  EXPECT_EQ(px(0, 2), (Rgb{0.0, 1.0, 0.0}));
  EXPECT_EQ(px(4, 2), (Rgb{1.0, 1.0, 1.0}));  // no fourth cell
  const Image other(3, 1);
  const Image* mixed[] = {&red, &other};
  EXPECT_THROW(tile_images(mixed, 2), std::invalid_argument);
}

}  // namespace
}  // namespace sfrida
