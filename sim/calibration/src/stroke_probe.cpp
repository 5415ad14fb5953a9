#include "sfrida/calibration/stroke_probe.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "sfrida/calibration/cutout.hpp"
#include "sfrida/core/color_difference.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/stroke/render.hpp"

namespace sfrida::sim {
namespace {

constexpr double kDotArea = 2e-6;          // [m^2] a mask component smaller than this is a dot
constexpr double kContinuityRadius = 1e-3;  // [m] paint this near the centreline counts
constexpr double kWidthReach = 0.008;       // [m] half the span searched across the stroke
constexpr double kCropWidth = 0.07, kCropHeight = 0.035;  // [m] grid image cell

double sample_max(const CoverageMap& map, const Eigen::Vector2d& p_C, double radius) {
  const Eigen::Vector2d uv = map.raster.to_pixel(p_C);
  const double r = radius * map.raster.scale();
  double best = 0.0;
  for (int v = static_cast<int>(std::floor(uv.y() - r)); v <= static_cast<int>(std::ceil(uv.y() + r)); ++v)
    for (int u = static_cast<int>(std::floor(uv.x() - r)); u <= static_cast<int>(std::ceil(uv.x() + r)); ++u) {
      if (u < 0 || v < 0 || u >= map.raster.width_px || v >= map.raster.height_px) continue;
      const double du = u + 0.5 - uv.x(), dv = v + 0.5 - uv.y();
      if (du * du + dv * dv <= r * r) best = std::max(best, map.at(u, v));
    }
  return best;
}

double coverage_at(const CoverageMap& map, const Eigen::Vector2d& p_C) {
  const Eigen::Vector2d uv = map.raster.to_pixel(p_C);
  const int u = static_cast<int>(std::floor(uv.x())), v = static_cast<int>(std::floor(uv.y()));
  if (u < 0 || v < 0 || u >= map.raster.width_px || v >= map.raster.height_px) return 0.0;
  return map.at(u, v);
}

/// Components of the seen mask other than the largest, under kDotArea.
int count_dots(const CoverageMap& map) {
  cv::Mat mask(map.raster.height_px, map.raster.width_px, CV_8U);
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) mask.at<unsigned char>(v, u) = map.at(u, v) >= kSeenCoverage ? 255 : 0;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
  const double texel = 1.0 / map.raster.scale();
  int largest = 0, dots = 0;
  for (int i = 1; i < n; ++i)
    if (largest == 0 || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(largest, cv::CC_STAT_AREA)) largest = i;
  for (int i = 1; i < n; ++i)
    if (i != largest && stats.at<int>(i, cv::CC_STAT_AREA) * texel * texel < kDotArea) ++dots;
  return dots;
}

Image crop(const Image& canvas, const CanvasRaster& raster, const Eigen::Vector2d& centre_C) {
  const int w = static_cast<int>(std::lround(kCropWidth * raster.scale()));
  const int h = static_cast<int>(std::lround(kCropHeight * raster.scale()));
  const Eigen::Vector2d c = raster.to_pixel(centre_C);
  const int u0 = static_cast<int>(std::lround(c.x())) - w / 2, v0 = static_cast<int>(std::lround(c.y())) - h / 2;
  Image out(w, h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      for (int k = 0; k < 3; ++k) {
        const int cu = u0 + u, cv_ = v0 + v;
        const bool inside = cu >= 0 && cv_ >= 0 && cu < canvas.width && cv_ < canvas.height;
        out.rgb[3 * (static_cast<std::size_t>(v) * w + u) + k] =
            inside ? canvas.rgb[3 * (static_cast<std::size_t>(cv_) * canvas.width + cu) + k] : 1.0;
      }
  return out;
}

struct Painted {
  CoverageMap map;
  Image canvas;
};

Painted paint_alone(const ProbeOptions& options, const planner::Plan& palette, const planner::Stroke& stroke, double speed_scale) {
  TwinPainterOptions painter = options.painter;
  painter.routine.min_jerk.stroke_speed *= speed_scale;
  TwinPainter twin(options.brush_file, palette, painter);
  const planner::Stroke strokes[] = {stroke};
  twin.paint(strokes);
  return {coverage_map(twin.twin().paint()), twin.twin().canvas_image()};
}

/// Per pixel, how much of `color` over white `img` shows: |img - 1| / |color - 1|.
std::vector<double> planned_alpha(const Image& img, const Rgb& color) {
  const double full = std::sqrt((1 - color[0]) * (1 - color[0]) + (1 - color[1]) * (1 - color[1]) + (1 - color[2]) * (1 - color[2]));
  std::vector<double> a(static_cast<std::size_t>(img.width) * img.height);
  for (std::size_t i = 0; i < a.size(); ++i) {
    double d = 0.0;
    for (int c = 0; c < 3; ++c) d += (1 - img.rgb[3 * i + c]) * (1 - img.rgb[3 * i + c]);
    a[i] = full > 0.0 ? std::sqrt(d) / full : 0.0;
  }
  return a;
}

void measure_crossings(const ProbeOptions& options, ProbeReport& report) {
  constexpr double kInside = 0.9;  // planned alpha of both strokes: the overlap's interior
  const std::array<Rgb, 3> colors{Rgb{0.12, 0.12, 0.45}, Rgb{0.95, 0.80, 0.15}, Rgb{0.75, 0.10, 0.08}};
  const std::array<std::pair<int, int>, 4> pairs{{{0, 1}, {2, 0}, {1, 2}, {0, 2}}};
  planner::Plan plan;
  plan.palette.assign(colors.begin(), colors.end());
  std::vector<planner::Stroke> strokes;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const Eigen::Vector2d centre(k % 2 == 0 ? 0.075 : 0.18, k < 2 ? 0.065 : 0.14);
    for (int which = 0; which < 2; ++which) {
      planner::Stroke s;
      s.length = 0.04;
      s.z = 0.5;
      s.angle = which == 0 ? 0.0 : 0.5 * std::numbers::pi;
      s.x = centre.x() - (which == 0 ? 0.02 : 0.0);
      s.y = centre.y() - (which == 0 ? 0.0 : 0.02);
      const int color = which == 0 ? pairs[k].first : pairs[k].second;
      s.color = colors[static_cast<std::size_t>(color)];
      s.palette_index = color;
      strokes.push_back(s);
    }
  }
  TwinPainter twin(options.brush_file, plan, options.painter);
  twin.paint(strokes);
  const Image canvas = twin.twin().canvas_image();
  const CanvasRaster raster = twin.twin().paint().raster();
  const planner::StrokeRenderer renderer(raster, options.model, planner::RenderOptions{1});
  const Image white(raster.width_px, raster.height_px);
  const Image planned = renderer.render(strokes, white);
  double sum = 0.0;
  long n = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const std::span<const planner::Stroke> first(&strokes[2 * k], 1), second(&strokes[2 * k + 1], 1);
    const auto a = planned_alpha(renderer.render(first, white), strokes[2 * k].color);
    const auto b = planned_alpha(renderer.render(second, white), strokes[2 * k + 1].color);
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a[i] < kInside || b[i] < kInside) continue;
      const Rgb p{planned.rgb[3 * i], planned.rgb[3 * i + 1], planned.rgb[3 * i + 2]};
      const Rgb c{canvas.rgb[3 * i], canvas.rgb[3 * i + 1], canvas.rgb[3 * i + 2]};
      sum += ciede2000(p, c);
      ++n;
    }
  }
  report.overlap_texels = n;
  report.overlap_delta_e = n > 0 ? sum / static_cast<double>(n) : 0.0;
  const Image* panels[] = {&planned, &canvas};
  report.crossings_image = tile_images(panels, 2);
}

}  // namespace

CoverageMap coverage_map(const PaintBuffer& paint) {
  CoverageMap map{paint.raster(), {}};
  map.coverage.resize(static_cast<std::size_t>(paint.width()) * paint.height());
  for (int v = 0; v < paint.height(); ++v)
    for (int u = 0; u < paint.width(); ++u) map.coverage[static_cast<std::size_t>(v) * paint.width() + u] = paint.coverage(u, v);
  return map;
}

double soft_iou(const CoverageMap& a, const CoverageMap& b) {
  if (a.coverage.size() != b.coverage.size()) throw std::invalid_argument("soft_iou: maps of different sizes");
  return soft_coverage_iou(a.coverage, b.coverage);
}

namespace {
/// Alpha-weighted centroid of the planner's footprint of `stroke` [m, frame C].
Eigen::Vector2d footprint_centroid(const CanvasRaster& raster, const planner::BrushModel& model, const planner::Stroke& stroke) {
  const planner::StrokeRenderer renderer(raster, model, planner::RenderOptions{1});
  const planner::Stroke one[] = {stroke};
  const auto alpha = planned_alpha(renderer.render(one, Image(raster.width_px, raster.height_px)), stroke.color);
  return coverage_centroid(alpha, PixelRect{0, 0, raster.width_px, raster.height_px}, raster, Eigen::Vector2d::Zero());
}
}  // namespace

StrokeShape measure_stroke_shape(const CoverageMap& map, const planner::Stroke& planned, const planner::BrushModel& model) {
  StrokeShape s;
  const double texel = 1.0 / map.raster.scale();
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  for (int v = 0; v < map.raster.height_px; ++v)
    for (int u = 0; u < map.raster.width_px; ++u) {
      const double c = map.at(u, v);
      if (c <= 0.0) continue;
      s.coverage_sum += c;
      s.peak_coverage = std::max(s.peak_coverage, c);
      weighted += c * map.raster.to_canvas({u + 0.5, v + 0.5});
    }
  const Eigen::Vector2d painted_centroid = s.coverage_sum > 0.0 ? Eigen::Vector2d(weighted / s.coverage_sum) : Eigen::Vector2d::Zero();
  s.coverage_sum *= texel * texel;
  // The planned centreline at ~0.25 mm steps.
  const int n = std::max(8, static_cast<int>(std::ceil(planner::arc_length(planned) / texel)));
  const auto line = planner::sample_centerline(planned, n + 1);
  Eigen::Vector2d planned_centroid = Eigen::Vector2d::Zero();
  int seen = 0;
  for (const auto& p : line) {
    planned_centroid += p;
    if (sample_max(map, p, kContinuityRadius) >= kSeenCoverage) ++seen;
  }
  planned_centroid /= static_cast<double>(line.size());
  s.continuity = static_cast<double>(seen) / static_cast<double>(line.size());
  s.centerline_offset = s.coverage_sum > 0.0 ? (painted_centroid - planned_centroid).norm() : INFINITY;
  if (s.coverage_sum > 0.0) {
    const Placement p = placement_of(painted_centroid, footprint_centroid(map.raster, model, planned), planned);
    s.offset = p.offset;
    s.offset_along = p.along;
    s.offset_across = p.across;
  } else {
    s.offset = s.offset_along = s.offset_across = INFINITY;
  }
  // Width: the seen span across the stroke at 21 points of its middle 60%.
  std::vector<double> widths;
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.2 + 0.6 * i / 20.0;
    const Eigen::Vector2d p = planner::centerline_point(planned, t);
    const Eigen::Vector2d d = planner::centerline_tangent(planned, t).normalized();
    const Eigen::Vector2d normal(-d.y(), d.x());
    int inside = 0;
    for (double q = -kWidthReach; q <= kWidthReach; q += 0.5 * texel)
      if (coverage_at(map, p + q * normal) >= kSeenCoverage) ++inside;
    widths.push_back(inside * 0.5 * texel);
  }
  std::nth_element(widths.begin(), widths.begin() + 10, widths.end());
  s.width = widths[10];
  s.dots = count_dots(map);
  return s;
}

std::vector<planner::Stroke> probe_grid(const CanvasSize& canvas, const Rgb& color) {
  std::vector<planner::Stroke> grid;
  for (double length : {0.020, 0.035, 0.050})
    for (double bend : {-0.010, 0.0, 0.010})
      for (double z : {0.2, 0.5, 0.8}) {
        planner::Stroke s;
        s.x = 0.5 * canvas.width - 0.5 * length;
        s.y = 0.5 * canvas.height;
        s.length = length;
        s.bend = bend;
        s.z = z;
        s.color = color;
        s.palette_index = 0;
        grid.push_back(s);
      }
  return grid;
}

namespace {
const Rgb kProbeColor{0.12, 0.12, 0.45};
}  // namespace

ProbedStrokes probe_strokes(const ProbeOptions& options, std::span<const planner::Stroke> strokes) {
  if (strokes.empty()) throw std::invalid_argument("probe_strokes: no strokes");
  planner::Plan palette;
  palette.palette = {kProbeColor};
  ProbedStrokes out;
  std::vector<Image> cells;
  for (std::size_t i = 0; i < strokes.size(); ++i) {
    if (options.progress) options.progress("probe: stroke " + std::to_string(i + 1) + "/" + std::to_string(strokes.size()));
    planner::Stroke s = strokes[i];
    s.color = kProbeColor;
    s.palette_index = 0;
    const Painted p = paint_alone(options, palette, s, 1.0);
    out.strokes.push_back({s, measure_stroke_shape(p.map, s, options.model)});
    cells.push_back(crop(p.canvas, p.map.raster, planner::centerline_point(s, 0.5)));
  }
  std::vector<const Image*> cell_ptrs;
  for (const Image& c : cells) cell_ptrs.push_back(&c);
  out.image = tile_images(cell_ptrs, 4);
  return out;
}

ProbeReport probe_brush(const ProbeOptions& options) {
  if (options.repeats < 2 || options.repeats > 9) throw std::invalid_argument("probe_brush: repeats must be in [2, 9]");
  const Rgb color = kProbeColor;
  planner::Plan palette;
  palette.palette = {color};
  const auto say = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  ProbeReport report;
  const auto grid = probe_grid(palette.canvas, color);
  std::vector<Image> cells;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    say("probe: grid stroke " + std::to_string(i + 1) + "/" + std::to_string(grid.size()));
    const Painted p = paint_alone(options, palette, grid[i], 1.0);
    report.grid.push_back({grid[i], measure_stroke_shape(p.map, grid[i], options.model)});
    cells.push_back(crop(p.canvas, p.map.raster, planner::centerline_point(grid[i], 0.5)));
    if (grid[i].bend == 0.0) {
      say("probe: grid stroke " + std::to_string(i + 1) + " at half speed");
      const Painted slow = paint_alone(options, palette, grid[i], 0.5);
      report.half_speed.push_back({grid[i], measure_stroke_shape(slow.map, grid[i], options.model)});
    }
  }
  // The grid image: one row per (length, bend), press across.
  std::vector<const Image*> cell_ptrs;
  for (const Image& c : cells) cell_ptrs.push_back(&c);
  report.grid_image = tile_images(cell_ptrs, 3);
  say("probe: crossing strokes");
  measure_crossings(options, report);
  // Repeats of the middle stroke (35 mm, unbent, press 0.5) at places 20 mm
  // apart along x: the same stroke relative to the canvas from the same load,
  // with the arm in another pose. At one place the twin repeats exactly (it is
  // deterministic), so this spread is the ceiling for a model of the stroke
  // that does not depend on where it lies.
  const planner::Stroke& repeated = grid[13];
  const double spacing = 0.020;  // 80 texels at 0.25 mm: the maps compare texel for texel
  std::vector<CoverageMap> maps;
  std::vector<int> shifts;
  for (int r = 0; r < options.repeats; ++r) {
    say("probe: repeat " + std::to_string(r + 1) + "/" + std::to_string(options.repeats));
    planner::Stroke moved = repeated;
    const int k = r - options.repeats / 2;
    moved.x += k * spacing;
    CoverageMap map = paint_alone(options, palette, moved, 1.0).map;
    shifts.push_back(static_cast<int>(std::lround(k * spacing * map.raster.scale())));
    maps.push_back(std::move(map));
  }
  for (std::size_t a = 0; a < maps.size(); ++a)
    for (std::size_t b = a + 1; b < maps.size(); ++b) {
      // Compare b moved back onto a: texel (u, v) of a against (u + shift_b - shift_a, v) of b.
      const int d = shifts[b] - shifts[a];
      double lo = 0.0, hi = 0.0;
      const int w = maps[a].raster.width_px, h = maps[a].raster.height_px;
      for (int v = 0; v < h; ++v)
        for (int u = std::max(0, -d); u < std::min(w, w - d); ++u) {
          const double ca = maps[a].at(u, v), cb = maps[b].at(u + d, v);
          lo += std::min(ca, cb);
          hi += std::max(ca, cb);
        }
      report.repeat_soft_iou.push_back(hi > 0.0 ? lo / hi : 1.0);
    }
  return report;
}

}  // namespace sfrida::sim
