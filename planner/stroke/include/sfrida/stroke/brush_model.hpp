#pragma once
/// The planner's stroke model parameters for one brush (`sfrida.brush_model` v3; v1 and v2 files load).
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "sfrida/stroke/stroke.hpp"

namespace sfrida::planner {

/// Where a fitted model came from.
struct BrushCalibration {
  std::string run;                 ///< run folder or description
  int fitted_strokes{};            ///< strokes used by the fit
  int heldout_strokes{};           ///< strokes held out of the fit
  double heldout_iou_before{};     ///< mean IoU on held-out strokes, default model
  double heldout_iou_after{};      ///< mean IoU on held-out strokes, fitted model
  bool operator==(const BrushCalibration&) const = default;
};

/// Analytic stroke model (docs/stroke_model.md#forward-model):
///  width(p)  = width_min + (width_max - width_min) * p^width_gamma     [m]
///  p(t)      : depth profile (start_depth, z, z, end_depth) along the stroke
///  edge      : logistic fall-off with scale edge_softness               [m]
///  alpha(s)  = opacity * exp(-depletion * s), s = arc length so far    [1/m]
///  painted length = length_gain * length + length_offset; bend *= bend_gain
///  painted start  = planned start + start_offset along the stroke      [m]
///  the width at arc position s follows the depth planned depth_lead further on [m]
///  touch-down / lift-off: the width is scaled by a taper that eases from
///  touchdown_width at the painted start to 1 over touchdown_length, and
///  likewise towards liftoff_width over liftoff_length before the end
///  drag: the tuft dragged trail_length behind off-tracks into (or out of) a bend
/// With start_depth = end_depth = 0.2 and start_offset = 0 (the defaults and
/// what a v1 file means) this is FRIDA's press profile, anchored at the start.
struct BrushModel {
  std::string brush{"round_8mm"};  ///< brush spec name (models/brushes/NAME.json)
  double width_min{0.0015};        ///< footprint width at press depth 0 [m]
  double width_max{0.0090};        ///< footprint width at press depth 1 [m]
  double width_gamma{1.0};         ///< exponent of the width curve
  double edge_softness{0.0004};    ///< logistic edge scale [m]
  double opacity{0.9};             ///< alpha with a full load, [0, 1]
  double depletion{4.0};           ///< paint load decay along the stroke [1/m]
  double length_gain{1.0};         ///< painted / planned length
  double length_offset{0.0};       ///< extra painted length [m]
  double bend_gain{1.0};           ///< painted / planned bend
  double start_offset{0.0};        ///< painted start ahead (+) or behind (-) the planned one [m]
  double start_depth{StrokeLimits::end_press};  ///< depth the width profile starts from
  double end_depth{StrokeLimits::end_press};    ///< depth the width profile ends at
  /// The width profile leads the planned press by this distance along the
  /// stroke [m]: a tuft dragged behind the holder is pressed deep sooner.
  double depth_lead{0.0};
  /// Width at the painted start as a share of the profile's width there; it
  /// eases to 1 over touchdown_length [m]: the tuft lands with a blob (> 1)
  /// or a point (< 1) and splays over a distance, not over a third of the
  /// stroke. 1 (the default, and what a v1/v2 file means) is no taper.
  double touchdown_width{1.0};
  double touchdown_length{0.003};
  /// The same towards the painted end: how the tuft lifts off.
  double liftoff_width{1.0};
  double liftoff_length{0.003};
  /// How far the tuft drags behind the holder at full press [m]. A dragged
  /// tuft off-tracks to the inside of a bend, as a trailer does: the paint
  /// fills the concave side of a short bent stroke (docs/stroke_model.md).
  double trail_length{0.0};
  /// The largest planned |bend| [m] the off-tracking follows; beyond it the
  /// drag stays at this bend's. `sfrida calibrate` sets it to the largest
  /// |bend| of its stroke set, so the model does not extrapolate the drag.
  double trail_bend_limit{0.03};
  std::optional<BrushCalibration> calibration{};
  bool operator==(const BrushModel&) const = default;

  /// Footprint width at press depth z [m].
  double width_at(double z) const;
  /// Depth of the width profile at t in [0, 1] along a stroke pressed to z:
  /// start_depth, rising linearly to z at t = 1/3, z until 2/3, then to end_depth.
  double depth_at(double z, double t) const;
};

/// The touch-down or lift-off taper at `distance` [m] from the painted end it
/// belongs to: width_share + (1 - width_share) u (2 - u), u = distance /
/// length, and 1 from u = 1 on (a quadratic ease, smooth where it joins 1).
struct EndTaper {
  double value{1.0};
  double d_distance{0.0};  ///< d(value)/d(distance) [1/m]
};
EndTaper end_taper(double distance, double width_share, double length);

nlohmann::json to_json(const BrushModel& model);
/// Strict: throws InputError naming `file`, the JSON path and the value.
BrushModel brush_model_from_json(const nlohmann::json& j, const std::string& file);
BrushModel read_brush_model(const std::filesystem::path& path);
void write_brush_model(const std::filesystem::path& path, const BrushModel& model);

/// Throws InputError (file "brush model") when a parameter is out of range.
void validate(const BrushModel& model, const std::string& file = "brush model");

}  // namespace sfrida::planner
