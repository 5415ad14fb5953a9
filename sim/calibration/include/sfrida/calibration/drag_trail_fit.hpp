#pragma once
/// Fitting the brush's drag trail scale (docs/trajectory.md, "Bristle drag")
/// from a painted calibration set: where each stroke's paint lies along its
/// chord against its plan tells how much more or less the routine should have
/// led the tip (docs/calibration.md#the-drag-trail).
#include "sfrida/calibration/brush_fit.hpp"
#include "sfrida/robot/brush_spec.hpp"

namespace sfrida::sim {

struct DragTrailFit {
  double used_scale{};     ///< the scale the set was painted with
  double fitted_scale{};   ///< the scale that would have centred the paint on the plan
  double mean_along{};     ///< mean painted-minus-planned centroid along the chord [m] (> 0: ahead)
  double mean_across{};    ///< the same across the chord (left positive) [m]
  int strokes{};           ///< strokes with paint that entered the fit
};

/// Each stroke k's paint centroid (coverage-weighted over its cut-out) sits
/// along_k ahead of its planned centreline centroid; the lead is scale *
/// reach(p_k), reach(p) = sqrt(2 L p - p^2), p_k = z_k * press_range, and
/// paint moves with the lead one for one, so the fitted scale is the least
/// squares fit of used * reach_k - along_k = scale * reach_k, clamped to [0, 2].
DragTrailFit fit_drag_trail(const CalibrationData& data, const BrushSpec& used);

}  // namespace sfrida::sim
