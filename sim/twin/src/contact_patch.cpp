#include "sfrida/twin/contact_patch.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sfrida::sim {
namespace {

constexpr int kRoundEndSides = 16;  // polygon standing for the disc around each contact point

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

/// Andrew's monotone chain: the counter-clockwise hull, collinear points dropped.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (const auto& q : p) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], q) <= 0) --k;
    h[k++] = q;
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace

ContactPatch::ContactPatch(std::span<const Eigen::Vector2d> points, double margin) {
  if (points.empty()) return;
  // The hull grown by a disc is the hull of the discs around the points; each
  // disc is a circumscribed 16-gon, so the patch never falls short of the margin.
  const double r = std::max(margin, 0.0) / std::cos(std::numbers::pi / kRoundEndSides);
  std::vector<Eigen::Vector2d> grown;
  grown.reserve(points.size() * kRoundEndSides);
  for (const auto& p : points)
    for (int i = 0; i < kRoundEndSides; ++i) {
      const double a = 2.0 * std::numbers::pi * (i + 0.5) / kRoundEndSides;
      grown.emplace_back(p.x() + r * std::cos(a), p.y() + r * std::sin(a));
    }
  outline_ = convex_hull(std::move(grown));
}

double ContactPatch::area() const {
  double twice = 0.0;
  for (std::size_t i = 0; i < outline_.size(); ++i) {
    const auto& a = outline_[i];
    const auto& b = outline_[(i + 1) % outline_.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * std::abs(twice);
}

void ContactPatch::texels(const CanvasRaster& raster, std::vector<TexelSpan>& out) const {
  out.clear();
  if (outline_.size() < 3) return;
  std::vector<Eigen::Vector2d> px(outline_.size());
  double y_min = INFINITY, y_max = -INFINITY;
  for (std::size_t i = 0; i < outline_.size(); ++i) {
    px[i] = raster.to_pixel(outline_[i]);
    y_min = std::min(y_min, px[i].y());
    y_max = std::max(y_max, px[i].y());
  }
  // Texel (u, v) has its centre at (u + 0.5, v + 0.5).
  const int v0 = std::max(static_cast<int>(std::ceil(y_min - 0.5)), 0);
  const int v1 = std::min(static_cast<int>(std::floor(y_max - 0.5)), raster.height_px - 1);
  for (int v = v0; v <= v1; ++v) {
    const double y = v + 0.5;
    double x_min = INFINITY, x_max = -INFINITY;
    for (std::size_t i = 0; i < px.size(); ++i) {
      const auto& a = px[i];
      const auto& b = px[(i + 1) % px.size()];
      if ((a.y() - y) * (b.y() - y) > 0.0 || a.y() == b.y()) continue;  // the edge does not cross the row
      const double x = a.x() + (y - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
      x_min = std::min(x_min, x);
      x_max = std::max(x_max, x);
    }
    if (!(x_min <= x_max)) continue;
    const int u0 = std::max(static_cast<int>(std::ceil(x_min - 0.5)), 0);
    const int u1 = std::min(static_cast<int>(std::floor(x_max - 0.5)) + 1, raster.width_px);
    if (u0 < u1) out.push_back({v, u0, u1});
  }
}

}  // namespace sfrida::sim
