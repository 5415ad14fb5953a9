#pragma once
/// The canvas and the one conversion between canvas frame C and image pixels.
#include <Eigen/Core>

namespace sfrida {

/// Canvas size in metres (default 10 x 8 in, FRIDA's xArm canvas;
/// docs/stroke_model.md#canvas-frame-and-pixels).
struct CanvasSize {
  double width{0.254};   ///< along C's x [m]
  double height{0.2032}; ///< along C's y [m]
  bool operator==(const CanvasSize&) const = default;
};

/// An image raster laid over the canvas. Pixel (u, v): u to the right, v down,
/// row 0 at the canvas's top edge (y = height). Continuous pixel coordinates
/// put pixel i's centre at i + 0.5. The scale is isotropic: the raster is
/// `width_px` wide and round(width_px * height / width) tall.
/// This is the only place that does C <-> pixel arithmetic.
struct CanvasRaster {
  CanvasSize canvas{};
  int width_px{256};
  int height_px{205};

  static CanvasRaster with_width(const CanvasSize& canvas, int width_px);

  /// Pixels per metre.
  double scale() const { return width_px / canvas.width; }
  /// Point in C [m] -> continuous pixel coordinates (u, v).
  Eigen::Vector2d to_pixel(const Eigen::Vector2d& p_C) const {
    return {p_C.x() * scale(), (canvas.height - p_C.y()) * scale()};
  }
  /// Continuous pixel coordinates (u, v) -> point in C [m].
  Eigen::Vector2d to_canvas(const Eigen::Vector2d& uv) const {
    return {uv.x() / scale(), canvas.height - uv.y() / scale()};
  }
  /// A direction in C (x right, y up) -> the direction in pixels (v down).
  Eigen::Vector2d direction_to_pixel(const Eigen::Vector2d& d_C) const {
    return {d_C.x() * scale(), -d_C.y() * scale()};
  }
};

}  // namespace sfrida
