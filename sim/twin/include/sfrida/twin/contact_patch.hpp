#pragma once
/// The tuft's contact patch: the part of the canvas the loaded tuft wets in one
/// step. Paint sits in the film between touching bristles, not only on their
/// tips, so the patch is the convex hull of the bristle–canvas contact points
/// grown by the bristle radius (docs/twin.md#paint-transfer).
#include <span>
#include <vector>

#include <Eigen/Core>

#include "sfrida/core/canvas.hpp"

namespace sfrida::sim {

/// Texels [u0, u1) of row v.
struct TexelSpan {
  int v{}, u0{}, u1{};
};

/// A convex region of the canvas plane (canvas frame C, metres).
class ContactPatch {
 public:
  /// The hull of `points` grown by `margin` [m] (>= 0). The round ends are
  /// approximated by a 16-gon around each point (error 2% of the margin).
  /// No points: an empty patch.
  ContactPatch(std::span<const Eigen::Vector2d> points, double margin);

  bool empty() const { return outline_.empty(); }
  /// Counter-clockwise outline vertices.
  const std::vector<Eigen::Vector2d>& outline() const { return outline_; }
  double area() const;  ///< [m^2]

  /// The texels of `raster` whose centres lie inside the patch, clipped to the
  /// raster, row by row (top row first). `out` is cleared first.
  void texels(const CanvasRaster& raster, std::vector<TexelSpan>& out) const;

 private:
  std::vector<Eigen::Vector2d> outline_;
};

}  // namespace sfrida::sim
