#pragma once
/// What one stroke of the twin looks like: strokes painted one by one on a
/// fresh twin, each measured from the paint buffer's coverage map (width,
/// centre-line continuity, touch-down dots, placement), the same stroke
/// repeated, and at half speed (docs/twin.md#stroke-shape).
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "sfrida/core/canvas.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/stroke/stroke.hpp"
#include "sfrida/calibration/calibrate_twin.hpp"
#include "sfrida/twin/paint_buffer.hpp"

namespace sfrida::sim {

/// Coverage of the canvas by paint (opacity over the ground, [0, 1]) per texel.
struct CoverageMap {
  CanvasRaster raster;
  std::vector<double> coverage;  ///< row-major, raster size
  double at(int u, int v) const { return coverage[static_cast<std::size_t>(v) * raster.width_px + u]; }
};
CoverageMap coverage_map(const PaintBuffer& paint);

/// Σ min(c1, c2) / Σ max(c1, c2) over the texels (1 when both are empty).
double soft_iou(const CoverageMap& a, const CoverageMap& b);

/// A camera sees paint where coverage >= this (the cut-outs' mask threshold).
inline constexpr double kSeenCoverage = 0.5;

/// Shape figures of one painted stroke against its plan.
struct StrokeShape {
  double width{};            ///< median mask width across the middle 60% of the centreline [m]
  double continuity{};       ///< share of the planned centreline with paint seen within 1 mm
  double coverage_sum{};     ///< Σ coverage * texel area [m^2]
  double peak_coverage{};    ///< largest coverage
  int dots{};                ///< mask components under 2 mm² apart from the stroke (touch-down rosettes)
  /// Placement: coverage centroid to the centroid of the planner's footprint
  /// of the stroke (alpha-weighted, rendered with the probe's model) [m].
  double offset{};
  double offset_along{};   ///< the offset's component along the chord (+: ahead, towards the end) [m]
  double offset_across{};  ///< ... across it (+: to the chord's left, the side of a positive bend) [m]
  double centerline_offset{};  ///< coverage centroid to the planned centreline's centroid (uniform in t) [m]
};
/// `model` predicts the footprint the placement is measured against.
StrokeShape measure_stroke_shape(const CoverageMap& map, const planner::Stroke& planned, const planner::BrushModel& model);

/// The probe: a grid of single strokes, repeats of one, and the grid's
/// straight strokes at half speed, each on a fresh twin with a fresh load.
struct ProbeOptions {
  std::filesystem::path brush_file;
  TwinPainterOptions painter{};
  planner::BrushModel model{};  ///< the planner's stroke model the crossings are compared with
  int repeats{5};  ///< paintings of the repeated stroke, 20 mm apart along x (2-9)
  /// Progress lines ("probe: stroke 3/27"); empty: silent.
  std::function<void(const std::string&)> progress{};
};
struct ProbeStroke {
  planner::Stroke stroke;
  StrokeShape shape;
};
struct ProbeReport {
  std::vector<ProbeStroke> grid;        ///< lengths 20/35/50 mm x bends -10/0/+10 mm x press 0.2/0.5/0.8
  std::vector<ProbeStroke> half_speed;  ///< the grid's unbent strokes at half the stroke speed
  std::vector<double> repeat_soft_iou;  ///< soft IoU of each pair of repeats, aligned by their planned shift
  Image grid_image;                     ///< the grid's strokes side by side (canvas.png crops)
  /// Four pairs of crossing strokes of two colours, the second painted a few
  /// seconds after the first (the routine's cleaning and dip between): mean
  /// CIEDE2000 between the planner's render (options.model, strokes composited
  /// "over") and the canvas where both planned strokes cover (alpha >= 0.9).
  double overlap_delta_e{};
  long overlap_texels{};
  Image crossings_image;                ///< planned | painted, the crossings' canvas
};
/// The 27 strokes of the grid, centred on the canvas, in one color.
std::vector<planner::Stroke> probe_grid(const CanvasSize& canvas, const Rgb& color);
ProbeReport probe_brush(const ProbeOptions& options);

/// Given strokes (e.g. a plan's), each painted alone on a fresh twin where
/// it lies, in the probe's color, and measured as the grid's are: how the
/// twin paints the strokes a planner chose, one by one.
struct ProbedStrokes {
  std::vector<ProbeStroke> strokes;
  Image image;  ///< each stroke's canvas crop, side by side
};
ProbedStrokes probe_strokes(const ProbeOptions& options, std::span<const planner::Stroke> strokes);

}  // namespace sfrida::sim
