// Image-space terms (L2, multi-scale structure) and metrics (SSIM, mean L1).
#include "sfrida/objective/image_losses.hpp"

#include "sfrida/core/error.hpp"
#include "gaussian_window.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace sfrida::planner {
namespace {

Image random_image(int w, int h, std::uint64_t seed, double lo = 0.0, double hi = 1.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(lo, hi);
  Image img(w, h);
  for (double& c : img.rgb) c = U(rng);
  return img;
}

/// A smooth image with structure at several scales, plus noise.
Image pattern_image(int w, int h, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-0.1, 0.1);
  Image img(w, h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      for (int c = 0; c < 3; ++c)
        img.at(u, v, c) = std::clamp(0.5 + 0.3 * std::sin(0.21 * u + c) * std::cos(0.13 * v - c) + U(rng), 0.0, 1.0);
  return img;
}

/// SSIM written independently with OpenCV's filters, after OpenCV's
/// "Similarity check (PSNR and SSIM)" tutorial: GaussianBlur 11x11, sigma 1.5,
/// default border (BORDER_REFLECT_101), the mean of the map, averaged over channels.
double opencv_ssim(const Image& a, const Image& b) {
  cv::Mat I1(a.height, a.width, CV_64FC3), I2(b.height, b.width, CV_64FC3);
  std::copy(a.rgb.begin(), a.rgb.end(), I1.ptr<double>());
  std::copy(b.rgb.begin(), b.rgb.end(), I2.ptr<double>());
  const double C1 = 0.01 * 0.01, C2 = 0.03 * 0.03;
  cv::Mat I1_2 = I1.mul(I1), I2_2 = I2.mul(I2), I1_I2 = I1.mul(I2);
  cv::Mat mu1, mu2;
  cv::GaussianBlur(I1, mu1, cv::Size(11, 11), 1.5);
  cv::GaussianBlur(I2, mu2, cv::Size(11, 11), 1.5);
  cv::Mat mu1_2 = mu1.mul(mu1), mu2_2 = mu2.mul(mu2), mu1_mu2 = mu1.mul(mu2);
  cv::Mat s1, s2, s12;
  cv::GaussianBlur(I1_2, s1, cv::Size(11, 11), 1.5);
  s1 -= mu1_2;
  cv::GaussianBlur(I2_2, s2, cv::Size(11, 11), 1.5);
  s2 -= mu2_2;
  cv::GaussianBlur(I1_I2, s12, cv::Size(11, 11), 1.5);
  s12 -= mu1_mu2;
  // Scalar::all: a bare double would be added to the first channel only.
  cv::Mat t1 = 2 * mu1_mu2 + cv::Scalar::all(C1), t2 = 2 * s12 + cv::Scalar::all(C2), t3 = t1.mul(t2);
  t1 = mu1_2 + mu2_2 + cv::Scalar::all(C1);
  t2 = s1 + s2 + cv::Scalar::all(C2);
  cv::Mat map;
  cv::divide(t3, t1.mul(t2), map);
  const cv::Scalar m = cv::mean(map);
  return (m[0] + m[1] + m[2]) / 3.0;
}

/// Central differences of term at `n` random pixel channels against its gradient.
void check_term_gradient(const ObjectiveTerm& term, const Image& painting, int n, std::uint64_t seed) {
  std::vector<double> grad(painting.rgb.size(), 0.0);
  const double scale = 1.7;
  const double loss = term.image_loss_once(painting, scale, grad);
  EXPECT_TRUE(std::isfinite(loss));
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, painting.rgb.size() - 1);
  double largest = 0.0;
  for (double g : grad) largest = std::max(largest, std::abs(g));
  ASSERT_GT(largest, 0.0);
  const double h = 1e-6;
  for (int i = 0; i < n; ++i) {
    const std::size_t k = i < 4 ? static_cast<std::size_t>(i) * 3 : pick(rng);  // a corner, then random
    Image plus = painting, minus = painting;
    plus.rgb[k] += h;
    minus.rgb[k] -= h;
    const double fd = scale * (term.image_loss_once(plus, 1.0, {}) - term.image_loss_once(minus, 1.0, {})) / (2 * h);
    // Tiny: below 1e-4 of the largest component; there the error is judged against it.
    const double mag = std::max({std::abs(fd), std::abs(grad[k]), 1e-4 * largest});
    EXPECT_LE(std::abs(fd - grad[k]), 1e-4 * mag) << term.name() << " at " << k << ": fd " << fd << " analytic " << grad[k];
  }
}

TEST(ImageLosses, L2ValueAndGradient) {
  const Image a = random_image(20, 15, 1), b = random_image(20, 15, 2);
  const TargetL2Term term(b);
  double expected = 0.0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) expected += (a.rgb[i] - b.rgb[i]) * (a.rgb[i] - b.rgb[i]);
  expected /= static_cast<double>(a.rgb.size());
  EXPECT_NEAR(term.image_loss_once(a, 1.0, {}), expected, 1e-15);
  EXPECT_EQ(term.image_loss_once(b, 1.0, {}), 0.0);
  check_term_gradient(term, a, 30, 3);
  // The gradient is added into what the caller passes.
  std::vector<double> g(a.rgb.size(), 5.0);
  (void)term.image_loss_once(a, 0.0, g);
  EXPECT_EQ(g[7], 5.0);
}

TEST(ImageLosses, StructureGradientMatchesFiniteDifferences) {
  // 3 dyadic scales on a 48 x 40 image (down to 12 x 10), and an odd size.
  const Image target = pattern_image(48, 40, 4);
  const TargetStructureTerm term(target, 3);
  check_term_gradient(term, pattern_image(48, 40, 5), 40, 6);
  const Image odd_target = pattern_image(37, 23, 7);
  check_term_gradient(TargetStructureTerm(odd_target, 3), random_image(37, 23, 8), 40, 9);
  // Single scale on a very small image (the mirrored border wraps twice).
  check_term_gradient(TargetStructureTerm(random_image(5, 4, 10), 1), random_image(5, 4, 11), 20, 12);
}

TEST(ImageLosses, StructureDoesNotDependOnTheThreadCount) {
  // 150 x 97: five strips of rows at the finest scale, the last one partial.
  const Image target = pattern_image(150, 97, 21);
  const Image painting = pattern_image(150, 97, 22);
  Objective o;
  o.add(std::make_shared<TargetStructureTerm>(target, 3), 1.0);
  std::vector<double> losses;
  std::vector<std::vector<double>> grads;
  for (int threads : {1, 2, 3}) {
    ObjectiveWorkspace ws = o.make_workspace(threads);
    std::vector<double> g(painting.rgb.size());
    std::vector<StrokeGradient> gs;
    losses.push_back(o.evaluate(painting, {}, g, gs, ws));
    grads.push_back(g);
  }
  for (std::size_t i = 1; i < losses.size(); ++i) {
    EXPECT_EQ(losses[i], losses[0]) << i;  // exact doubles
    EXPECT_TRUE(grads[i] == grads[0]) << i;
  }
}

TEST(ImageLosses, StructureIsZeroOnTheTargetAndGrowsWithNoise) {
  const Image target = pattern_image(64, 48, 13);
  const TargetStructureTerm term(target);
  EXPECT_NEAR(term.image_loss_once(target, 1.0, {}), 0.0, 1e-12);
  Image slight = target, strong = target;
  std::mt19937_64 rng(14);
  std::normal_distribution<double> N(0.0, 1.0);
  for (std::size_t i = 0; i < target.rgb.size(); ++i) {
    const double n = N(rng);
    slight.rgb[i] += 0.02 * n;
    strong.rgb[i] += 0.2 * n;
  }
  const double ls = term.image_loss_once(slight, 1.0, {}), lst = term.image_loss_once(strong, 1.0, {});
  EXPECT_GT(ls, 0.0);
  EXPECT_GT(lst, ls);
  EXPECT_LT(lst, 2.0);
}

TEST(ImageLosses, SsimOfAnImageWithItselfIsOne) {
  const Image a = pattern_image(40, 30, 15);
  EXPECT_NEAR(ssim(a, a), 1.0, 1e-12);
  EXPECT_NEAR(ssim(Image(9, 9), Image(9, 9)), 1.0, 1e-12);
}

TEST(ImageLosses, SsimMatchesAnOpenCvComputation) {
  for (auto [w, h] : {std::pair{64, 48}, std::pair{33, 21}}) {
    const Image a = pattern_image(w, h, 16), b = random_image(w, h, 17);
    Image c = a;
    for (std::size_t i = 0; i < c.rgb.size(); ++i) c.rgb[i] = 0.7 * c.rgb[i] + 0.3 * b.rgb[i];
    EXPECT_NEAR(ssim(a, b), opencv_ssim(a, b), 1e-12) << w;
    EXPECT_NEAR(ssim(a, c), opencv_ssim(a, c), 1e-12) << w;
    EXPECT_GT(ssim(a, c), ssim(a, b));
  }
}

/// One channel of random values as a plane.
std::vector<double> random_plane(int w, int h, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> p(static_cast<std::size_t>(w) * h);
  for (double& v : p) v = U(rng);
  return p;
}

// Sizes: one sample, a border that wraps several times (under 6), just under
// and over the 11 taps, and a plane with a long plain middle in both axes.
const std::pair<int, int> kWindowSizes[] = {{1, 1}, {1, 7}, {4, 3}, {5, 9}, {10, 11}, {12, 13}, {40, 23}, {257, 35}};

TEST(GaussianWindow, MatchesOpenCvsMirroredGaussian) {
  for (auto [w, h] : kWindowSizes) {
    const std::vector<double> x = random_plane(w, h, 31);
    std::vector<double> ours(x.size()), scratch;
    detail::GaussianWindow(w, h).apply(x, ours, scratch);
    cv::Mat in(h, w, CV_64F, const_cast<double*>(x.data())), ref;
    cv::GaussianBlur(in, ref, cv::Size(11, 11), 1.5, 1.5, cv::BORDER_REFLECT_101);
    double worst = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) worst = std::max(worst, std::abs(ours[i] - ref.ptr<double>()[i]));
    EXPECT_LT(worst, 1e-14) << w << " x " << h;
  }
}

TEST(GaussianWindow, TheTransposeIsTheAdjoint) {
  // <G x, y> = <x, G^T y> for every x, y: checked on random planes, and on
  // the unit vectors of a small plane (every entry of G against G^T's).
  for (auto [w, h] : kWindowSizes) {
    const detail::GaussianWindow G(w, h);
    const std::vector<double> x = random_plane(w, h, 41), y = random_plane(w, h, 42);
    std::vector<double> gx(x.size()), gty(x.size()), scratch;
    G.apply(x, gx, scratch);
    G.apply_transpose(y, gty, scratch);
    double lhs = 0.0, rhs = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      lhs += gx[i] * y[i];
      rhs += x[i] * gty[i];
      scale += std::abs(gx[i] * y[i]);
    }
    EXPECT_NEAR(lhs, rhs, 1e-14 * std::max(1.0, scale)) << w << " x " << h;
  }
  const int w = 7, h = 4, n = w * h;
  const detail::GaussianWindow G(w, h);
  std::vector<double> e(n), col(n), row(n), scratch;
  for (int i = 0; i < n; ++i) {
    std::fill(e.begin(), e.end(), 0.0);
    e[i] = 1.0;
    G.apply(e, col, scratch);  // column i of G
    for (int j = 0; j < n; ++j) {
      std::vector<double> ej(n, 0.0);
      ej[j] = 1.0;
      G.apply_transpose(ej, row, scratch);  // column j of G^T
      EXPECT_NEAR(col[j], row[i], 1e-16) << i << ", " << j;
    }
  }
}

TEST(GaussianWindow, TheVectorAndThePlainFormsGiveTheSameBits) {
  for (auto [w, h] : kWindowSizes) {
    const std::vector<double> x = random_plane(w, h, 51);
    std::vector<double> a(x.size()), b(x.size()), scratch;
    detail::GaussianWindow(w, h, true).apply(x, a, scratch);
    detail::GaussianWindow(w, h, false).apply(x, b, scratch);
    EXPECT_TRUE(a == b) << w << " x " << h;
    detail::GaussianWindow(w, h, true).apply_transpose(x, a, scratch);
    detail::GaussianWindow(w, h, false).apply_transpose(x, b, scratch);
    EXPECT_TRUE(a == b) << w << " x " << h;
  }
}

TEST(GaussianWindow, RefusesPlanesOfTheWrongSize) {
  const detail::GaussianWindow G(8, 6);
  std::vector<double> in(48), out(47), scratch;
  EXPECT_THROW(G.apply(in, out, scratch), std::invalid_argument);
  EXPECT_THROW(detail::GaussianWindow(0, 6), std::invalid_argument);
}

TEST(ImageLosses, SsimOfFlatImagesHasItsClosedForm) {
  // Flat images: no variance, so SSIM = (2 m1 m2 + C1) / (m1^2 + m2^2 + C1).
  const double m1 = 0.3, m2 = 0.7, C1 = 1e-4;
  const double expected = (2 * m1 * m2 + C1) / (m1 * m1 + m2 * m2 + C1);
  EXPECT_NEAR(ssim(Image(16, 12, Rgb{m1, m1, m1}), Image(16, 12, Rgb{m2, m2, m2})), expected, 1e-12);
}

TEST(ImageLosses, MeanL1) {
  EXPECT_DOUBLE_EQ(mean_l1(Image(4, 3, Rgb{0.2, 0.5, 1.0}), Image(4, 3, Rgb{0.3, 0.5, 0.4})), (0.1 + 0.0 + 0.6) / 3.0);
  const Image a = random_image(7, 5, 18);
  EXPECT_EQ(mean_l1(a, a), 0.0);
}

TEST(ImageLosses, RejectsMismatchedSizes) {
  EXPECT_THROW((void)ssim(Image(4, 4), Image(4, 5)), std::invalid_argument);
  EXPECT_THROW((void)mean_l1(Image(4, 4), Image(5, 4)), std::invalid_argument);
  const TargetL2Term term(Image(4, 4));
  EXPECT_THROW((void)term.image_loss_once(Image(3, 4), 1.0, {}), std::invalid_argument);
}

// One range for a term's weight (ObjectiveLimits), checked where terms are added.
TEST(Objective, RefusesAWeightOutsideItsRange) {
  Objective o;
  const auto term = std::make_shared<TargetL2Term>(Image(4, 4));
  EXPECT_NO_THROW(o.add(term, ObjectiveLimits::weight.hi));
  for (const double w : {-1e-9, 1.5e6, std::nan("")}) EXPECT_THROW(o.add(term, w), InputError) << w;
  EXPECT_EQ(o.entries().size(), 1u);
}

}  // namespace
}  // namespace sfrida::planner
