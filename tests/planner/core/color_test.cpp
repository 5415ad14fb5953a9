#include "sfrida/core/color.hpp"

#include <gtest/gtest.h>

namespace sfrida {

TEST(Color, WhiteAndBlackInLab) {
  const Lab w = rgb_to_lab({1, 1, 1});
  EXPECT_NEAR(w.L, 100.0, 1e-4);
  EXPECT_NEAR(w.a, 0.0, 1e-3);
  EXPECT_NEAR(w.b, 0.0, 1e-3);
  EXPECT_NEAR(rgb_to_lab({0, 0, 0}).L, 0.0, 1e-9);
}

TEST(Color, SrgbRedMatchesPublishedLab) {
  // sRGB red (D65): L* 53.24, a* 80.09, b* 67.20 (Lindbloom's calculator).
  const Lab red = rgb_to_lab({1, 0, 0});
  EXPECT_NEAR(red.L, 53.24, 0.01);
  EXPECT_NEAR(red.a, 80.09, 0.02);
  EXPECT_NEAR(red.b, 67.20, 0.02);
}

TEST(Color, LabRoundTrip) {
  for (Rgb c : {Rgb{0.2, 0.4, 0.6}, Rgb{0.9, 0.1, 0.3}, Rgb{0.5, 0.5, 0.5}}) {
    const Rgb back = lab_to_rgb(rgb_to_lab(c));
    EXPECT_NEAR(back.r, c.r, 1e-6);
    EXPECT_NEAR(back.g, c.g, 1e-6);
    EXPECT_NEAR(back.b, c.b, 1e-6);
  }
}

}  // namespace sfrida
