#pragma once
// Private to the renderer: one stroke's footprint geometry in pixel
// coordinates (the polyline, its radii, per-segment constants) and the
// derivatives of the polyline with respect to the stroke parameters.
// docs/stroke_model.md gives the equations.
#include <array>
#include <cstdint>

#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/core/canvas.hpp"
#include "sfrida/stroke/stroke.hpp"

namespace sfrida::planner::detail {

/// Segments of the centreline polyline; a multiple of 3 so that the kinks of
/// the press profile (t = 1/3, 2/3) fall on vertices.
inline constexpr int kSegments = 18;
inline constexpr int kPoints = kSegments + 1;
/// The logistic edge is cut where it has fallen to sigmoid(-kEdgeCut) and
/// renormalised to reach 0 there, so alpha stays continuous and the footprint
/// is bounded.
inline constexpr double kEdgeCut = 8.0;
/// Shortest painted length [m] (length_offset may be negative).
inline constexpr double kMinPaintedLength = 1e-5;

struct V2 {
  double x{}, y{};
};

/// Stroke parameter indices of the polyline derivative table.
enum GeomParam : int { kPx = 0, kPy, kPangle, kPlength, kPbend, kPz, kGeomParams };

struct Footprint {
  bool visible{false};   ///< some pixel centre may be painted
  int u0{}, u1{}, v0{}, v1{};  ///< inclusive pixel index ranges, clipped to the image
  std::array<V2, kPoints> P{};      ///< polyline vertices [px]
  std::array<double, kPoints> r{};  ///< footprint radius at each vertex [px]
  // per segment k: P[k] -> P[k+1]
  std::array<V2, kSegments> D{};
  std::array<double, kSegments> inv_d2{}, inv_len{}, len{}, cum{}, dr{}, taper{};
  std::array<std::int8_t, kSegments> dominated{};  ///< +1: f = 1, -1: f = 0 (one end disc holds the other)
  std::array<double, kSegments> bu0{}, bu1{}, bv0{}, bv1{};  ///< segment reach box [px]
  std::array<V2, kSegments> mid{};
  std::array<double, kSegments> rb2{};  ///< squared radius of the segment's bounding disc
  V2 E{};           ///< chord P[N] - P[0] [px]
  double inv_e2{};  ///< 1 / |E|^2
  Rgb color{};
  // backward tables
  std::array<std::array<V2, kPoints>, kGeomParams> dP{};  ///< dP[i]/d(param) [px per SI unit]
  std::array<double, kPoints> dr_dz{};                    ///< dr[i]/dz [px]
  std::array<double, kPoints> dr_dlength{};               ///< dr[i]/d(length) [px/m] (depth_lead, tapers, off-tracking)
  std::array<double, kPoints> dr_dbend{};                 ///< dr[i]/d(bend) [px/m] (off-tracking)
};

/// Per-raster constants of the stroke model.
struct ModelConstants {
  double edge_px{};       ///< logistic scale e [px]
  double depletion_px{};  ///< load decay per pixel of arc length
  double opacity{};
  double sig0{};          ///< sigmoid(-kEdgeCut)
  double inv_one_minus_sig0{};
  double cut_px{};        ///< X below -cut_px paints nothing
};

ModelConstants model_constants(const CanvasRaster& raster, const BrushModel& model);

/// Builds the footprint of `stroke` on `raster`.
void build_footprint(const Stroke& stroke, const CanvasRaster& raster, const BrushModel& model,
                     const ModelConstants& mc, Footprint& out);

}  // namespace sfrida::planner::detail
