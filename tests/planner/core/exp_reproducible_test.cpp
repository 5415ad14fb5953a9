// The project's own exp (sfrida/core/exp_reproducible.hpp) against glibc's.
#include "sfrida/core/exp_reproducible.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace sfrida {
namespace {

TEST(ExpReproducible, IsWithinTwoUlpOfTheLibraryExp) {
  // Over the arguments the callers pass (the renderer's edge, -X / e down to
  // a few hundred, its load, -depletion s near 0; the colour goals' -d^2 /
  // (2 sigma^2) down to about -100) and the whole clamped range.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> wide(-700.0, 700.0), near(-40.0, 9.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = i % 2 ? wide(rng) : near(rng);
    const double e = sfrida::detail::exp_reproducible(x), r = std::exp(x);
    worst = std::max(worst, std::abs(e - r) / (std::nextafter(r, INFINITY) - r));
  }
  EXPECT_LE(worst, 2.0);
  EXPECT_EQ(sfrida::detail::exp_reproducible(0.0), 1.0);
  EXPECT_EQ(sfrida::detail::exp_reproducible(-1e6), sfrida::detail::exp_reproducible(-700.0));  // clamped, a normal number
  EXPECT_GT(sfrida::detail::exp_reproducible(-1e6), 0.0);
}

}  // namespace
}  // namespace sfrida
