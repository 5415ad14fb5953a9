#pragma once
/// The brush-tip path of one stroke in canvas frame C: hover above the start,
/// down to the approach height, press along the press profile while following
/// the Bézier centreline, lift (docs/stroke_model.md#the-stroke-and-its-valid-ranges;
/// heights: docs/trajectory.md#clearances-and-the-paint-schedule).
#include <vector>

#include <Eigen/Core>

#include "sfrida/stroke/stroke.hpp"

namespace sfrida::sim {

/// Heights and sampling of a stroke's brush path (FRIDA's defaults).
struct BrushPathOptions {
  double hover_height{0.030};     ///< tip above the canvas before the stroke [m]
  double approach_height{0.005};  ///< tip above the canvas where the slow press begins [m]
  double lift_height{0.040};      ///< tip above the canvas after the stroke [m]
  double spacing{0.0005};         ///< largest distance between path samples [m]
};

/// What a piece of the path does; pieces are timed one by one (they meet at corners).
enum class BrushPieceKind {
  descend,  ///< hover height -> approach height (not in contact)
  press,    ///< approach height -> the stroke's first tip height (reaches into contact)
  paint,    ///< along the centreline at tip height -press_depth(t) * press_range (contact)
  lift,     ///< stroke end -> lift height (leaves contact)
};

/// One piece: tip positions in C [m], at least 2, consecutive ones at most `spacing` apart.
struct BrushPathPiece {
  BrushPieceKind kind{BrushPieceKind::paint};
  std::vector<Eigen::Vector3d> points_C;
};

/// The four pieces of one stroke, in order: descend, press, paint, lift.
struct StrokeBrushPath {
  std::vector<BrushPathPiece> pieces;
  Eigen::Vector3d hover_C() const { return pieces.front().points_C.front(); }  ///< start of the path
  Eigen::Vector3d end_C() const { return pieces.back().points_C.back(); }      ///< end of the path
};

/// Tip height in C for press depth z: canvas surface (z = 0) minus z * press_range [m].
inline double tip_height_for_press(double press_depth, double press_range) { return -press_depth * press_range; }

/// The brush path of `stroke`; `press_range` [m] comes from the brush spec.
StrokeBrushPath stroke_brush_path(const planner::Stroke& stroke, double press_range, const BrushPathOptions& options = {});

/// Points from a to b, consecutive ones at most `spacing` apart (both ends included).
std::vector<Eigen::Vector3d> straight_path(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double spacing);

/// The polyline through `points` resampled at equal arc-length steps, none
/// longer than its longest segment; the ends are kept, repeated points dropped
/// (a single point if all are the same).
std::vector<Eigen::Vector3d> evenly_spaced(const std::vector<Eigen::Vector3d>& points);

/// The polyline with its corners blended: each point becomes the
/// triangle-weighted mean (weights 1 − d/radius over arc-length distance d) of
/// the polyline within `radius` of it, the polyline extended by point
/// reflection through its ends. The ends stay where they are, straight runs
/// stay straight, and a corner of small angle θ moves inwards by about
/// θ·radius/6 (docs/trajectory.md#timing-a-path). One point out per point in.
std::vector<Eigen::Vector3d> blend_corners(const std::vector<Eigen::Vector3d>& points, double radius);

}  // namespace sfrida::sim
