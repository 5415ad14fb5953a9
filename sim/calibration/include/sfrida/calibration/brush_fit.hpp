#pragma once
/// Fitting the planner's stroke model (brush_model.json) to stroke cut-outs:
/// Levenberg-Marquardt on the renderer's image residual inside the strokes'
/// regions, with a quarter of the strokes held out to check the fit.
/// The renderer differentiates the strokes, not the model's parameters, so
/// the Jacobian is by central differences over the fitted model parameters
/// (13, or 18 with BrushFitOptions::model_version 3).
#include <cstdint>
#include <vector>

#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/core/canvas.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/stroke/stroke.hpp"
#include "sfrida/calibration/cutout.hpp"

namespace sfrida::sim {

/// What the fit sees: registered photos before and after each stroke was
/// painted (composited: each stroke's region holds its own batch's photos),
/// the planned strokes and their cut-outs.
struct CalibrationData {
  CanvasRaster raster{};
  Image before{}, after{};             ///< raster-sized
  std::vector<planner::Stroke> strokes{};       ///< as planned
  std::vector<StrokeCutout> cutouts{}; ///< one per stroke, same order
};

/// What the fit minimises over the cut-outs' RGB differences
/// (docs/calibration.md#the-fit).
enum class FitLoss {
  l2,      ///< sum of squares: the expected coverage where edges are uncertain; paints best
  robust,  ///< Charbonnier (smooth L1) at kRobustLossScale: sharp edges, the held-out soft IoU's own measure
};

/// Where the Charbonnier loss turns from square to absolute value: about the
/// photo's noise per channel, so noise is fitted in squares and misplaced
/// edges count by their area, as the soft IoU counts them.
inline constexpr double kRobustLossScale = 0.02;

struct BrushFitOptions {
  FitLoss loss{FitLoss::l2};  ///< what the fit minimises (docs/calibration.md#the-fit)
  /// Which model form is fitted: 2 fits the thirteen parameters of
  /// brush_model v2 (the tapers and the drag stay neutral), 3 all eighteen.
  /// 2 is the default: it paints best (docs/calibration.md#model-forms).
  int model_version{2};
  int max_iterations{30};         ///< Levenberg-Marquardt iterations
  double heldout_fraction{0.25};  ///< share of the strokes kept out of the fit
  std::uint64_t seed{1};          ///< picks the held-out strokes
  int threads{1};                 ///< renderer threads
};

/// Planned (rendered with a model) against painted for one stroke.
struct StrokeScore {
  std::size_t stroke{};
  double iou{};   ///< masks at coverage kMaskAlpha
  double soft_iou{};  ///< coverages: sum min / sum max
  double ssim{};  ///< over the stroke's region
  double l1{};    ///< mean absolute difference over the region
  /// Placement: the painted coverage's centroid to the model's (both
  /// coverage-weighted over the region) [m]; along the stroke's chord
  /// (+: ahead) and across it (+: the chord's left).
  double offset{}, offset_along{}, offset_across{};
};

struct BrushFitResult {
  planner::BrushModel model{};                    ///< fitted (calibration record filled)
  std::vector<std::size_t> fit{}, heldout{};  ///< stroke indices
  std::vector<StrokeScore> heldout_before{}, heldout_after{};  ///< initial vs fitted model
  double loss_before{}, loss_after{};   ///< mean loss per residual over the fit regions (FitLoss)
  FitLoss loss{};   ///< what was minimised
  int iterations{};
  int renders{};
  int fitted_parameters{};  ///< 13 (model version 2) or 18 (3)
  double mean_iou_before{}, mean_iou_after{}, mean_ssim_before{}, mean_ssim_after{};
  double mean_soft_iou_before{}, mean_soft_iou_after{};
  double mean_offset_before{}, mean_offset_after{}, max_offset_after{};  ///< held-out placement [m]
};

/// The indices held out of the fit: a seeded shuffle's first round(n * fraction)
/// (at least one when n >= 2).
std::vector<std::size_t> heldout_indices(std::size_t n, double fraction, std::uint64_t seed);

/// Renders `which` strokes with `model` over data.before and scores them.
std::vector<StrokeScore> score_strokes(const CalibrationData& data, const planner::BrushModel& model,
                                       const std::vector<std::size_t>& which, int threads = 1);

/// Mean squared residual of the strokes `which` rendered with `model`
/// against data.after, over their regions.
double fit_loss(const CalibrationData& data, const planner::BrushModel& model, const std::vector<std::size_t>& which,
                int threads = 1);

/// Fits every parameter of `initial` except the brush name, within the
/// ranges brush_model.json accepts. Deterministic.
BrushFitResult fit_brush_model(const CalibrationData& data, const planner::BrushModel& initial, const BrushFitOptions& options = {});

}  // namespace sfrida::sim
