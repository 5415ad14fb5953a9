#pragma once
/// The canvas paint buffer: per texel, the amount of wet paint (in coats) and
/// its Kubelka–Munk K/S, over a white ground. It is what the twin paints on
/// and the texture the renderer shows (docs/twin.md, "Paint").
#include <cstdint>
#include <iosfwd>
#include <vector>

#include <Eigen/Core>

#include "sfrida/core/canvas.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/twin/paint_mixing.hpp"

namespace sfrida::sim {

/// Rectangle of texels [u0, u1) x [v0, v1) (v = row, 0 at the top).
struct TexelRect {
  int u0{}, v0{}, u1{}, v1{};
  bool empty() const { return u1 <= u0 || v1 <= v0; }
};

/// Paint on the canvas. Linear reflectance per channel over a ground of
/// reflectance g: R = (1 - o) * g + o * R_KM(ks), o = 1 - exp(-hiding * amount).
/// Two views: the paint over white (canvas.png: what was painted) and the
/// paint over the canvas's own ground (the texture: white with the printed
/// registration markers, when a ground is set).
class PaintBuffer {
 public:
  /// `texel_size` [m] (> 0); the raster is round(width / texel_size) texels
  /// wide (CanvasRaster::with_width). `hiding` > 0 [1/coat].
  PaintBuffer(const CanvasSize& canvas, double texel_size, double hiding);

  const CanvasRaster& raster() const { return raster_; }
  int width() const { return raster_.width_px; }    ///< texels along x
  int height() const { return raster_.height_px; }  ///< texels along y
  double texel_area() const;                        ///< [m^2]

  /// Spreads `volume` [coat*m^2] of paint `ks` uniformly over the texels whose
  /// centres lie within `radius` [m] of `p_C` (at least the nearest texel).
  /// Returns the volume that landed on the canvas (0 when off the canvas).
  double deposit(const Eigen::Vector2d& p_C, double radius, double volume, const KsColor& ks);

  double amount(int u, int v) const { return amount_[index(u, v)]; }  ///< [coat]
  KsColor ks(int u, int v) const;                                     ///< mixture K/S of texel
  double total_volume() const;                                        ///< [coat*m^2]

  /// The displayed sRGB colour of one texel, 8 bits per channel.
  void texel_rgb8(int u, int v, unsigned char out[3]) const;
  /// The whole buffer over white as 8-bit sRGB, rows top-down (canvas.png's bytes).
  const std::vector<unsigned char>& rgb8();
  /// Sets the ground the paint lies on (sRGB, raster size), e.g. white with
  /// the corner markers. Throws InputError when the size differs.
  void set_ground(const Image& ground);
  /// The buffer over its ground as 8-bit sRGB, rows top-down (the texture);
  /// the same as rgb8() when no ground was set.
  const std::vector<unsigned char>& shown_rgb8();
  /// As a planner Image (values k/255).
  Image image();
  /// Texels changed since the last call (and forgets them).
  TexelRect take_dirty();

  /// Raw state (amounts and K/S sums) for checkpoints; exact round trip.
  void save(std::ostream& out) const;
  /// Throws RuntimeFailure when the stream does not hold a buffer of this size.
  void load(std::istream& in);

 private:
  std::size_t index(int u, int v) const { return static_cast<std::size_t>(v) * raster_.width_px + u; }
  void refresh_rgb8(const TexelRect& r);
  void texel_over(std::size_t i, const double* ground, unsigned char out[3]) const;
  CanvasRaster raster_;
  double hiding_;
  std::vector<double> amount_;   // coats
  std::vector<double> ks_sum_;   // 3 per texel: sum of amount * K/S
  std::vector<unsigned char> rgb8_;
  std::vector<double> ground_;             // 3 per texel, linear; empty: white
  std::vector<unsigned char> shown_rgb8_;  // over the ground (when set)
  TexelRect dirty_{};       // for take_dirty()
  TexelRect rgb8_stale_{};  // rgb8_ needs refresh here
};

}  // namespace sfrida::sim
