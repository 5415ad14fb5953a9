#include "sfrida/motion/brush_path.hpp"

#include <algorithm>
#include <cmath>

namespace sfrida::sim {

std::vector<Eigen::Vector3d> straight_path(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double spacing) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
  std::vector<Eigen::Vector3d> out;
  out.reserve(n + 1);
  for (int i = 0; i <= n; ++i) out.push_back(a + (b - a) * (static_cast<double>(i) / n));
  return out;
}

namespace {

/// Arc length at each point of a polyline.
std::vector<double> arc_lengths(const std::vector<Eigen::Vector3d>& p) {
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
  return s;
}

}  // namespace

std::vector<Eigen::Vector3d> evenly_spaced(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> p;
  for (const Eigen::Vector3d& x : points)
    if (p.empty() || (x - p.back()).norm() >= 1e-9) p.push_back(x);
  if (p.size() < 2) return p;
  const std::vector<double> s = arc_lengths(p);
  double longest = 0.0;
  for (std::size_t i = 1; i < s.size(); ++i) longest = std::max(longest, s[i] - s[i - 1]);
  const int n = std::max(1, static_cast<int>(std::ceil(s.back() / longest - 1e-9)));
  std::vector<Eigen::Vector3d> out{p.front()};
  out.reserve(static_cast<std::size_t>(n) + 1);
  std::size_t k = 1;
  for (int i = 1; i < n; ++i) {
    const double at = s.back() * i / n;
    while (k + 1 < s.size() && s[k] < at) ++k;
    const double u = std::clamp((at - s[k - 1]) / (s[k] - s[k - 1]), 0.0, 1.0);
    out.push_back(p[k - 1] + u * (p[k] - p[k - 1]));
  }
  out.push_back(p.back());
  return out;
}

std::vector<Eigen::Vector3d> blend_corners(const std::vector<Eigen::Vector3d>& points, double radius) {
  const std::size_t n = points.size();
  if (n < 3 || !(radius > 0.0)) return points;
  const std::vector<double> s = arc_lengths(points);
  // The polyline extended by point reflection through both ends (an odd
  // extension: the mean at an end is the end itself).
  std::vector<Eigen::Vector3d> x;
  std::vector<double> sx;
  for (std::size_t i = n - 1; i >= 1; --i)
    if (s[i] < radius) {
      x.push_back(2.0 * points.front() - points[i]);
      sx.push_back(-s[i]);
    }
  for (std::size_t i = 0; i < n; ++i) {
    x.push_back(points[i]);
    sx.push_back(s[i]);
  }
  for (std::size_t i = n - 1; i-- > 0;) {
    if (s.back() - s[i] >= radius) break;
    x.push_back(2.0 * points.back() - points[i]);
    sx.push_back(2.0 * s.back() - s[i]);
  }
  std::vector<Eigen::Vector3d> out(n);
  std::size_t lo = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (sx[lo] <= s[i] - radius) ++lo;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double weight = 0.0;
    for (std::size_t j = lo; j < x.size() && sx[j] < s[i] + radius; ++j) {
      // Each point stands for half its two segments (uneven spacing).
      const double share = 0.5 * (sx[std::min(j + 1, x.size() - 1)] - sx[j > 0 ? j - 1 : 0]);
      const double w = (1.0 - std::abs(sx[j] - s[i]) / radius) * share;
      sum += w * x[j];
      weight += w;
    }
    out[i] = weight > 0.0 ? Eigen::Vector3d(sum / weight) : points[i];
  }
  out.front() = points.front();
  out.back() = points.back();
  return out;
}

StrokeBrushPath stroke_brush_path(const planner::Stroke& stroke, double press_range, const BrushPathOptions& options) {
  StrokeBrushPath path;
  const Eigen::Vector2d start = planner::centerline_point(stroke, 0.0), end = planner::centerline_point(stroke, 1.0);
  const Eigen::Vector3d hover(start.x(), start.y(), options.hover_height);
  const Eigen::Vector3d approach(start.x(), start.y(), options.approach_height);
  const Eigen::Vector3d first(start.x(), start.y(), tip_height_for_press(planner::press_depth_at(stroke.z, 0.0), press_range));
  path.pieces.push_back({BrushPieceKind::descend, straight_path(hover, approach, options.spacing)});
  path.pieces.push_back({BrushPieceKind::press, straight_path(approach, first, options.spacing)});
  // The centreline sampled finely enough in t that chords stay below `spacing`
  // (the arc length bounds the chord lengths; the depth changes add little).
  const double len = planner::arc_length(stroke) + 2.0 * press_range;
  const int n = std::max(16, static_cast<int>(std::ceil(len / options.spacing)));
  BrushPathPiece paint{BrushPieceKind::paint, {}};
  paint.points_C.reserve(n + 1);
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const Eigen::Vector2d c = planner::centerline_point(stroke, t);
    paint.points_C.emplace_back(c.x(), c.y(), tip_height_for_press(planner::press_depth_at(stroke.z, t), press_range));
  }
  const Eigen::Vector3d last = paint.points_C.back();
  path.pieces.push_back(std::move(paint));
  path.pieces.push_back(
      {BrushPieceKind::lift, straight_path(last, Eigen::Vector3d(end.x(), end.y(), options.lift_height), options.spacing)});
  return path;
}

}  // namespace sfrida::sim
