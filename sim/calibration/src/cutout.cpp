#include "sfrida/calibration/cutout.hpp"

#include <algorithm>
#include <cmath>

#include "sfrida/core/error.hpp"

namespace sfrida::sim {

PixelRect to_pixel_rect(const CanvasRect& rect, const CanvasRaster& raster) {
  // Pixel i's centre is at i + 0.5: the first centre at or past the edge.
  const Eigen::Vector2d a = raster.to_pixel({rect.x0, rect.y1}), b = raster.to_pixel({rect.x1, rect.y0});
  PixelRect r;
  r.u0 = std::clamp(static_cast<int>(std::ceil(a.x() - 0.5)), 0, raster.width_px);
  r.v0 = std::clamp(static_cast<int>(std::ceil(a.y() - 0.5)), 0, raster.height_px);
  r.u1 = std::clamp(static_cast<int>(std::floor(b.x() - 0.5)) + 1, r.u0, raster.width_px);
  r.v1 = std::clamp(static_cast<int>(std::floor(b.y() - 0.5)) + 1, r.v0, raster.height_px);
  return r;
}

std::vector<double> paint_alpha(const Image& before, const Image& after, const PixelRect& region, const Rgb& paint) {
  if (before.width != after.width || before.height != after.height)
    throw InputError("cut-out", "", "the before and after photos differ in size");
  std::vector<double> alpha;
  alpha.reserve(static_cast<std::size_t>(std::max(0, region.count())));
  for (int v = region.v0; v < region.v1; ++v)
    for (int u = region.u0; u < region.u1; ++u) {
      double num = 0.0, den = 0.0;
      for (int c = 0; c < 3; ++c) {
        const double d = before.at(u, v, c) - paint[c];
        num += (before.at(u, v, c) - after.at(u, v, c)) * d;
        den += d * d;
      }
      // A canvas already the paint's color shows no new paint.
      alpha.push_back(den > 1e-6 ? std::clamp(num / den, 0.0, 1.0) : 0.0);
    }
  return alpha;
}

StrokeCutout cut_out_stroke(const Image& before, const Image& after, const planner::Stroke& stroke, std::size_t index,
                            const CanvasRaster& raster, double margin) {
  StrokeCutout cut;
  cut.stroke = index;
  cut.region = to_pixel_rect(stroke_region(stroke, raster.canvas, margin), raster);
  cut.alpha = paint_alpha(before, after, cut.region, stroke.color);
  const Eigen::Vector2d p0 = planner::centerline_point(stroke, 0.0), p1 = planner::centerline_point(stroke, 1.0);
  Eigen::Vector2d dir = p1 - p0;
  dir = dir.norm() > 1e-12 ? Eigen::Vector2d(dir.normalized()) : Eigen::Vector2d(1.0, 0.0);
  double n = 0.0, sum_alpha = 0.0, lo = 1e9, hi = -1e9;
  Rgb sum{};
  std::size_t k = 0;
  for (int v = cut.region.v0; v < cut.region.v1; ++v)
    for (int u = cut.region.u0; u < cut.region.u1; ++u, ++k) {
      if (cut.alpha[k] < kMaskAlpha) continue;
      n += 1.0;
      sum_alpha += cut.alpha[k];
      for (int c = 0; c < 3; ++c) sum[c] += after.at(u, v, c);
      const double s = raster.to_canvas({u + 0.5, v + 0.5}).dot(dir);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
  if (n > 0.0) {
    cut.opacity = sum_alpha / n;
    cut.color = {sum.r / n, sum.g / n, sum.b / n};
    const double px = 1.0 / raster.scale();
    cut.area = n * px * px;
    cut.painted_length = hi - lo + px;
    cut.painted_width = cut.area / cut.painted_length;
  }
  return cut;
}

double soft_coverage_iou(const std::vector<double>& a, const std::vector<double>& b) {
  double lo = 0.0, hi = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    lo += std::min(a[i], b[i]);
    hi += std::max(a[i], b[i]);
  }
  return hi > 0.0 ? lo / hi : 1.0;
}

double mask_iou(const std::vector<double>& a, const std::vector<double>& b) {
  std::size_t inter = 0, uni = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    const bool x = a[i] >= kMaskAlpha, y = b[i] >= kMaskAlpha;
    inter += (x && y) ? 1 : 0;
    uni += (x || y) ? 1 : 0;
  }
  return uni == 0 ? 1.0 : static_cast<double>(inter) / static_cast<double>(uni);
}

Image crop(const Image& image, const PixelRect& r) {
  Image out(r.width(), r.height());
  for (int v = 0; v < r.height(); ++v)
    for (int u = 0; u < r.width(); ++u)
      for (int c = 0; c < 3; ++c) out.at(u, v, c) = image.at(r.u0 + u, r.v0 + v, c);
  return out;
}

Eigen::Vector2d coverage_centroid(const std::vector<double>& alpha, const PixelRect& region, const CanvasRaster& raster,
                                  const Eigen::Vector2d& fallback) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double total = 0.0;
  std::size_t k = 0;
  for (int v = region.v0; v < region.v1; ++v)
    for (int u = region.u0; u < region.u1; ++u, ++k) {
      sum += alpha[k] * raster.to_canvas({u + 0.5, v + 0.5});
      total += alpha[k];
    }
  return total > 0.0 ? Eigen::Vector2d(sum / total) : fallback;
}

Placement placement_of(const Eigen::Vector2d& painted, const Eigen::Vector2d& modelled, const planner::Stroke& stroke) {
  const Eigen::Vector2d miss = painted - modelled;
  const Eigen::Vector2d chord(std::cos(stroke.angle), std::sin(stroke.angle));
  return {miss.norm(), miss.dot(chord), miss.dot(Eigen::Vector2d(-chord.y(), chord.x()))};
}

}  // namespace sfrida::sim
