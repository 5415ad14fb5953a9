#pragma once
/// Stroke cut-outs: the difference between the registered photos before and
/// after a batch of non-overlapping strokes gives each stroke's mask, color
/// and opacity.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "sfrida/core/canvas.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/stroke/stroke.hpp"
#include "sfrida/calibration/calibrate_strokes.hpp"

namespace sfrida::sim {

/// Pixels [u0, u1) x [v0, v1) of a raster.
struct PixelRect {
  int u0{}, v0{}, u1{}, v1{};
  int width() const { return u1 - u0; }
  int height() const { return v1 - v0; }
  int count() const { return width() * height(); }
  bool operator==(const PixelRect&) const = default;
};

/// The pixels whose centres lie inside `rect` (clipped to the raster).
PixelRect to_pixel_rect(const CanvasRect& rect, const CanvasRaster& raster);

/// Coverage of paint `paint` per pixel of `region`: after = before (1 - a) + a paint
/// solved for a by least squares over the three channels, clamped to [0, 1].
/// Row-major, region.count() values.
std::vector<double> paint_alpha(const Image& before, const Image& after, const PixelRect& region, const Rgb& paint);

/// Mask threshold on the coverage.
inline constexpr double kMaskAlpha = 0.5;

/// One painted stroke as seen on the photos.
struct StrokeCutout {
  std::size_t stroke{};          ///< index in the plan
  PixelRect region{};            ///< where it was cut out
  std::vector<double> alpha{};   ///< coverage, row-major over region, [0, 1]
  Rgb color{};                   ///< mean painted color where alpha >= kMaskAlpha
  double opacity{};              ///< mean alpha where alpha >= kMaskAlpha (0 when nothing was painted)
  double area{};                 ///< painted area (alpha >= kMaskAlpha) [m^2]
  double painted_length{};       ///< mask extent along the stroke's chord [m]
  double painted_width{};        ///< area / painted_length [m]
};

/// Cuts stroke `index` of `strokes` out of the registered photos (raster size)
/// inside its region (stroke_region() with `margin`), relative to its planned color.
StrokeCutout cut_out_stroke(const Image& before, const Image& after, const planner::Stroke& stroke, std::size_t index,
                            const CanvasRaster& raster, double margin);

/// Intersection over union of two coverage maps of one region, thresholded at kMaskAlpha.
/// Two empty masks give 1.
double mask_iou(const std::vector<double>& a, const std::vector<double>& b);
/// Soft IoU of two coverage maps: sum min(a, b) / sum max(a, b) (1 when both are empty).
double soft_coverage_iou(const std::vector<double>& a, const std::vector<double>& b);

/// The region's pixels of `image` as an image of their own.
Image crop(const Image& image, const PixelRect& region);

/// Coverage-weighted centroid of `alpha` (row-major over `region`) [m, frame
/// C]; `fallback` when nothing is covered.
Eigen::Vector2d coverage_centroid(const std::vector<double>& alpha, const PixelRect& region, const CanvasRaster& raster,
                                  const Eigen::Vector2d& fallback);

/// Where paint lies against where a model puts it: the distance between
/// their centroids and its components along a stroke's chord (+: ahead,
/// towards the end) and across it (+: the chord's left, the side a positive
/// bend bulges to) [m].
struct Placement {
  double offset{}, along{}, across{};
};
Placement placement_of(const Eigen::Vector2d& painted, const Eigen::Vector2d& modelled, const planner::Stroke& stroke);

}  // namespace sfrida::sim
