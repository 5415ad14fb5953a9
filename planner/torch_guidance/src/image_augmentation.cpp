#include "sfrida/torch_guidance/image_augmentation.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace sfrida::planner {
namespace {

// FRIDA's transforms (its clip_loss augment_trans): RandomPerspective with
// distortion_scale 0.5 moves each corner inward by up to half of half the
// side; RandomResizedCrop with scale (0.7, 0.9) and torchvision's default
// ratio (3/4, 4/3), redrawn up to 10 times when the crop does not fit
// (then the whole image).
constexpr double kCornerShift = 0.5 * 0.5;
constexpr double kCropAreaLo = 0.7, kCropAreaHi = 0.9;
constexpr double kRatioLo = 3.0 / 4.0, kRatioHi = 4.0 / 3.0;
constexpr int kCropTries = 10;

// SplitMix64 (Steele, Lea & Flood 2014): a small generator whose output is
// the same on every platform (std's distributions are not).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t state) : state_(state) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [lo, hi) from the top 53 bits.
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

using Point = std::array<double, 2>;
constexpr std::array<Point, 4> kCorners{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};

// The homography that takes from[i] to to[i] (four points, no three on a line).
Eigen::Matrix3d homography(const std::array<Point, 4>& from, const std::array<Point, 4>& to) {
  Eigen::Matrix<double, 8, 8> a;
  Eigen::Matrix<double, 8, 1> b;
  for (int i = 0; i < 4; ++i) {
    const double x = from[static_cast<std::size_t>(i)][0], y = from[static_cast<std::size_t>(i)][1];
    const double u = to[static_cast<std::size_t>(i)][0], v = to[static_cast<std::size_t>(i)][1];
    a.row(2 * i) << x, y, 1, 0, 0, 0, -x * u, -y * u;
    a.row(2 * i + 1) << 0, 0, 0, x, y, 1, -x * v, -y * v;
    b(2 * i) = u;
    b(2 * i + 1) = v;
  }
  const Eigen::Matrix<double, 8, 1> h = a.partialPivLu().solve(b);
  Eigen::Matrix3d m;
  m << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  return m;
}

// The perspective part: the corners move inward, so the view's pixel at
// corners[i] shows the source's corner i.
void random_perspective(SplitMix64& rng, AugmentedView& view) {
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t k = 0; k < 2; ++k) {
      const double inward = rng.uniform(0.0, kCornerShift);
      view.corners[i][k] = kCorners[i][k] == 0.0 ? inward : 1.0 - inward;
    }
}

// The crop part, as fractions of the warped image's width and height.
void random_crop(SplitMix64& rng, int width, int height, AugmentedView& view) {
  const double aspect = static_cast<double>(width) / height;
  double fw = 1.0, fh = 1.0;
  for (int t = 0; t < kCropTries; ++t) {
    const double area = rng.uniform(kCropAreaLo, kCropAreaHi);
    const double ratio = std::exp(rng.uniform(std::log(kRatioLo), std::log(kRatioHi)));
    // A crop of w x h pixels with w h = area W H and w / h = ratio.
    const double w = std::sqrt(area * ratio / aspect), h = std::sqrt(area / (ratio / aspect));
    if (w <= 1.0 && h <= 1.0) {
      fw = w;
      fh = h;
      break;
    }
  }
  view.crop_w = fw;
  view.crop_h = fh;
  view.crop_x = rng.uniform(0.0, 1.0 - fw);
  view.crop_y = rng.uniform(0.0, 1.0 - fh);
}

}  // namespace

std::uint64_t augmentation_key(const Image& painting, const ImageAugmentation& augmentation) {
  std::uint64_t key = augmentation.seed ^ 0x5F52494441554753ULL;  // "_RIDAUGS": apart from other uses of the seed
  if (augmentation.draw == AugmentationDraw::per_painting) {
    // FNV-1a over the pixels' bit patterns, one 64-bit word at a time.
    std::uint64_t h = 0xCBF29CE484222325ULL;
    for (const double x : painting.rgb) h = (h ^ std::bit_cast<std::uint64_t>(x)) * 0x100000001B3ULL;
    key ^= SplitMix64(h).next();
  }
  return SplitMix64(key).next();
}

std::vector<AugmentedView> draw_views(int count, std::uint64_t key, int width, int height) {
  if (count < 0 || width < 1 || height < 1) throw std::invalid_argument("draw_views: count >= 0, size >= 1");
  SplitMix64 rng(key);
  std::vector<AugmentedView> views(static_cast<std::size_t>(count));
  for (AugmentedView& view : views) {
    // Perspective first, then the crop of its result (FRIDA's order), so a
    // view position goes through the crop into the warped image, then back
    // through the warp into the source.
    random_perspective(rng, view);
    random_crop(rng, width, height, view);
    Eigen::Matrix3d crop;
    crop << view.crop_w, 0, view.crop_x, 0, view.crop_h, view.crop_y, 0, 0, 1;
    const Eigen::Matrix3d m = homography(view.corners, kCorners) * crop;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) view.to_source[static_cast<std::size_t>(3 * r + c)] = m(r, c) / m(2, 2);
  }
  return views;
}

std::vector<double> sampling_grid(const AugmentedView& view, int width, int height) {
  const auto& h = view.to_source;
  std::vector<double> grid(2 * static_cast<std::size_t>(width) * height);
  std::size_t i = 0;
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c) {
      const double u = (c + 0.5) / width, v = (r + 0.5) / height;  // pixel centres
      const double w = h[6] * u + h[7] * v + h[8];
      grid[i++] = 2.0 * (h[0] * u + h[1] * v + h[2]) / w - 1.0;
      grid[i++] = 2.0 * (h[3] * u + h[4] * v + h[5]) / w - 1.0;
    }
  return grid;
}

}  // namespace sfrida::planner
