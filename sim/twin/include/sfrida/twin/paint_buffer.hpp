#pragma once
/// The canvas paint buffer: per texel a wet layer (amount in coats and its
/// Kubelka–Munk K/S) over the dry paint (composited color and opacity) over
/// the ground. It is what the twin paints on and the texture the renderer
/// shows (docs/twin.md#paint-model).
#include <algorithm>
#include <cstdint>
#include <iosfwd>
#include <string_view>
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

/// The smallest rectangle holding both (an empty one adds nothing).
inline TexelRect unite(const TexelRect& a, const TexelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.u0, b.u0), std::min(a.v0, b.v0), std::max(a.u1, b.u1), std::max(a.v1, b.v1)};
}

/// Paint on the canvas. Displayed linear reflectance per channel over a ground
/// of reflectance g: under = dry + (1 - dry_opacity) g (dry paint premultiplied),
/// R = (1 - o) under + o R_KM(ks), o = 1 - exp(-hiding * wet amount).
/// Two views: the paint over white (canvas.png: what was painted) and the
/// paint over the canvas's own ground (the texture: white with the printed
/// registration markers, when a ground is set).
class PaintBuffer {
 public:
  /// `texel_size` [m] (> 0); the raster is round(width / texel_size) texels
  /// wide (CanvasRaster::with_width). `hiding` > 0 [1/coat]. `tooth_seed`
  /// fixes the canvas's grain (tooth()).
  PaintBuffer(const CanvasSize& canvas, double texel_size, double hiding, std::uint64_t tooth_seed = 1);

  const CanvasRaster& raster() const { return raster_; }
  int width() const { return raster_.width_px; }    ///< texels along x
  int height() const { return raster_.height_px; }  ///< texels along y
  double texel_area() const;                        ///< [m^2]
  std::size_t index(int u, int v) const { return static_cast<std::size_t>(v) * raster_.width_px + u; }

  /// Wet paint of texel i: amount [coat] and K/S (zero when dry).
  double wet_amount(std::size_t i) const { return wet_amount_[i]; }
  KsColor wet_ks(std::size_t i) const;
  /// Replaces the wet paint of texel i (amount >= 0 [coat], K/S) at sim time
  /// `now` [s]; it dries open_time after the last such change (dry()).
  void set_wet(int u, int v, double amount, const KsColor& ks, double now);
  /// Sim time [s] the wet paint of texel i last changed.
  double wet_since(std::size_t i) const { return wet_since_[i]; }
  /// Lays the wet paint of texel (u, v) under whatever comes next: it joins
  /// the dry layer (covered by a new film, no longer picked up), as dry()
  /// does for one texel.
  void bury_wet(int u, int v);
  /// The canvas's grain at texel i in [0, 1): how far the weave stands
  /// proud of the film; a thinning brush misses the high texels first.
  double tooth(std::size_t i) const { return tooth_[i]; }
  /// Dries all wet paint last changed before sim time `before` [s]: it
  /// becomes part of the dry layer (covering what is under it, no longer
  /// picked up by the brush).
  void dry(double before);

  double amount(int u, int v) const;    ///< wet + dry paint [coat]
  double coverage(int u, int v) const;  ///< opacity of all the paint over the ground, in [0, 1]
  double total_volume() const;          ///< wet + dry [coat*m^2]

  /// The displayed sRGB color of one texel, 8 bits per channel.
  void texel_rgb8(int u, int v, unsigned char out[3]) const;
  /// The whole buffer over white as 8-bit sRGB, rows top-down (canvas.png's bytes).
  const std::vector<unsigned char>& rgb8();
  /// Sets the ground the paint lies on (sRGB, raster size), e.g. white with
  /// the corner markers. Throws std::invalid_argument when the size differs.
  void set_ground(const Image& ground);
  /// The buffer over its ground as 8-bit sRGB, rows top-down (the texture);
  /// the same as rgb8() when no ground was set.
  const std::vector<unsigned char>& shown_rgb8();
  /// As a planner Image (values k/255).
  Image image();
  /// Texels changed since the last call (and forgets them).
  TexelRect take_dirty();

  /// Raw state for checkpoints; exact round trip.
  void save(std::ostream& out) const;
  /// The bytes save() writes.
  std::size_t saved_size() const;
  /// Throws RuntimeFailure unless `saved` begins with what save() of a buffer
  /// of this size writes (header, a wet region inside the canvas, the length).
  void check_saved(std::string_view saved) const;
  /// Throws RuntimeFailure when the stream does not hold a buffer of this
  /// size; nothing changes then unless the stream ends inside the texels
  /// (check_saved first to rule that out).
  void load(std::istream& in);

 private:
  void touch(int u, int v);
  void composite_wet_into_dry(std::size_t i);
  void dry_texel(int u, int v);
  void refresh_rgb8(const TexelRect& r);
  void texel_over(std::size_t i, const double* ground, unsigned char out[3]) const;
  CanvasRaster raster_;
  double hiding_;
  std::vector<double> wet_amount_;   // coats
  std::vector<double> wet_ks_sum_;   // 3 per texel: sum of amount * K/S
  std::vector<double> wet_since_;    // sim time of the last change [s]
  // The dry layer in fixed point (docs/twin.md#paint-model): 16 bits of
  // opacity and reflectance are finer than the 8-bit sRGB it is shown in, and
  // a checkpoint of a painted canvas compresses to a few MB (doubles' low
  // mantissa bytes do not compress).
  std::vector<std::uint32_t> dry_amount_;  // coats * kDryAmountScale (accounting)
  std::vector<std::uint16_t> dry_alpha_;   // opacity of the dry layer * 65535
  std::vector<std::uint16_t> dry_color_;   // 3 per texel: premultiplied linear reflectance * 65535
  double dry_alpha(std::size_t i) const { return dry_alpha_[i] * (1.0 / 65535.0); }
  double dry_color(std::size_t k) const { return dry_color_[k] * (1.0 / 65535.0); }
  std::vector<float> tooth_;
  std::vector<unsigned char> rgb8_;
  std::vector<double> ground_;             // 3 per texel, linear; empty: white
  std::vector<unsigned char> shown_rgb8_;  // over the ground (when set)
  TexelRect wet_{};         // holds every wet texel
  TexelRect dirty_{};       // for take_dirty()
  TexelRect rgb8_stale_{};  // rgb8_ needs refresh here
};

}  // namespace sfrida::sim
