#include "sfrida/twin/paint_buffer.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <string>

#include "sfrida/core/error.hpp"

namespace sfrida::sim {
namespace {

TexelRect unite(const TexelRect& a, const TexelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.u0, b.u0), std::min(a.v0, b.v0), std::max(a.u1, b.u1), std::max(a.v1, b.v1)};
}

constexpr std::uint32_t kMagic = 0x53465042;  // "SFPB"

}  // namespace

PaintBuffer::PaintBuffer(const CanvasSize& canvas, double texel_size, double hiding)
    : raster_(CanvasRaster::with_width(canvas, static_cast<int>(std::lround(canvas.width / texel_size)))),
      hiding_(hiding) {
  if (!(texel_size > 0.0) || raster_.width_px < 1 || raster_.height_px < 1)
    throw InputError("paint", "texel_size", "must give at least one texel");
  const std::size_t n = static_cast<std::size_t>(raster_.width_px) * raster_.height_px;
  amount_.assign(n, 0.0);
  ks_sum_.assign(3 * n, 0.0);
  rgb8_.assign(3 * n, 255);
}

double PaintBuffer::texel_area() const {
  const double s = 1.0 / raster_.scale();
  return s * s;
}

double PaintBuffer::deposit(const Eigen::Vector2d& p_C, double radius, double volume, const KsColor& ks) {
  if (!(volume > 0.0)) return 0.0;
  const Eigen::Vector2d uv = raster_.to_pixel(p_C);
  const double r_px = std::max(radius, 0.0) * raster_.scale();
  const int W = raster_.width_px, H = raster_.height_px;
  // Texel i's centre is at i + 0.5 (continuous pixel coordinates).
  int u0 = static_cast<int>(std::ceil(uv.x() - r_px - 0.5)), u1 = static_cast<int>(std::floor(uv.x() + r_px - 0.5));
  int v0 = static_cast<int>(std::ceil(uv.y() - r_px - 0.5)), v1 = static_cast<int>(std::floor(uv.y() + r_px - 0.5));
  // Count texels in the disc (also those off the canvas: their share is lost).
  long inside = 0, on_canvas = 0;
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      const double du = u + 0.5 - uv.x(), dv = v + 0.5 - uv.y();
      if (du * du + dv * dv <= r_px * r_px) {
        ++inside;
        if (u >= 0 && u < W && v >= 0 && v < H) ++on_canvas;
      }
    }
  const bool nearest_only = inside == 0;
  if (nearest_only) {  // footprint smaller than a texel: the nearest one
    u0 = u1 = static_cast<int>(std::floor(uv.x()));
    v0 = v1 = static_cast<int>(std::floor(uv.y()));
    inside = 1;
    on_canvas = (u0 >= 0 && u0 < W && v0 >= 0 && v0 < H) ? 1 : 0;
  }
  if (on_canvas == 0) return 0.0;
  const double coats = volume / (static_cast<double>(inside) * texel_area());
  TexelRect touched{W, H, 0, 0};
  for (int v = std::max(v0, 0); v <= std::min(v1, H - 1); ++v)
    for (int u = std::max(u0, 0); u <= std::min(u1, W - 1); ++u) {
      const double du = u + 0.5 - uv.x(), dv = v + 0.5 - uv.y();
      if (!nearest_only && du * du + dv * dv > r_px * r_px) continue;
      const std::size_t i = index(u, v);
      amount_[i] += coats;
      for (int c = 0; c < 3; ++c) ks_sum_[3 * i + c] += coats * ks[c];
      touched = {std::min(touched.u0, u), std::min(touched.v0, v), std::max(touched.u1, u + 1), std::max(touched.v1, v + 1)};
    }
  dirty_ = unite(dirty_, touched);
  rgb8_stale_ = unite(rgb8_stale_, touched);
  return volume * static_cast<double>(on_canvas) / static_cast<double>(inside);
}

KsColor PaintBuffer::ks(int u, int v) const {
  const std::size_t i = index(u, v);
  KsColor k{};
  if (amount_[i] <= 0.0) return k;
  for (int c = 0; c < 3; ++c) k[c] = ks_sum_[3 * i + c] / amount_[i];
  return k;
}

double PaintBuffer::total_volume() const {
  double sum = 0.0;
  for (double a : amount_) sum += a;
  return sum * texel_area();
}

void PaintBuffer::texel_over(std::size_t i, const double* ground, unsigned char out[3]) const {
  static constexpr double kWhite[3] = {1.0, 1.0, 1.0};
  if (ground == nullptr) ground = kWhite;
  const double a = amount_[i];
  const double opacity = a > 0.0 ? 1.0 - std::exp(-hiding_ * a) : 0.0;
  for (int c = 0; c < 3; ++c) {
    const double paint = a > 0.0 ? reflectance_from_ks(ks_sum_[3 * i + c] / a) : 0.0;
    const double r = (1.0 - opacity) * ground[c] + opacity * paint;
    const double s = std::clamp(linear_to_srgb(r), 0.0, 1.0);
    out[c] = static_cast<unsigned char>(std::lround(s * 255.0));
  }
}

void PaintBuffer::texel_rgb8(int u, int v, unsigned char out[3]) const { texel_over(index(u, v), nullptr, out); }

void PaintBuffer::refresh_rgb8(const TexelRect& r) {
  for (int v = r.v0; v < r.v1; ++v)
    for (int u = r.u0; u < r.u1; ++u) {
      const std::size_t i = index(u, v);
      texel_over(i, nullptr, &rgb8_[3 * i]);
      if (!ground_.empty()) texel_over(i, &ground_[3 * i], &shown_rgb8_[3 * i]);
    }
}

const std::vector<unsigned char>& PaintBuffer::rgb8() {
  if (!rgb8_stale_.empty()) refresh_rgb8(rgb8_stale_);
  rgb8_stale_ = {};
  return rgb8_;
}

void PaintBuffer::set_ground(const Image& ground) {
  if (ground.width != raster_.width_px || ground.height != raster_.height_px)
    throw InputError("paint", "ground", "must be " + std::to_string(raster_.width_px) + " x " +
                                            std::to_string(raster_.height_px) + " texels");
  ground_.resize(ground.rgb.size());
  for (std::size_t k = 0; k < ground.rgb.size(); ++k) ground_[k] = srgb_to_linear(std::clamp(ground.rgb[k], 0.0, 1.0));
  shown_rgb8_.assign(ground.rgb.size(), 255);
  rgb8_stale_ = {0, 0, raster_.width_px, raster_.height_px};
  dirty_ = rgb8_stale_;
}

const std::vector<unsigned char>& PaintBuffer::shown_rgb8() {
  const auto& painted = rgb8();  // refreshes both views
  return ground_.empty() ? painted : shown_rgb8_;
}

Image PaintBuffer::image() {
  const auto& bytes = rgb8();
  Image img(raster_.width_px, raster_.height_px);
  for (std::size_t i = 0; i < bytes.size(); ++i) img.rgb[i] = bytes[i] / 255.0;
  return img;
}

TexelRect PaintBuffer::take_dirty() {
  const TexelRect r = dirty_;
  dirty_ = {};
  return r;
}

void PaintBuffer::save(std::ostream& out) const {
  const std::uint32_t header[3] = {kMagic, static_cast<std::uint32_t>(raster_.width_px),
                                   static_cast<std::uint32_t>(raster_.height_px)};
  out.write(reinterpret_cast<const char*>(header), sizeof header);
  out.write(reinterpret_cast<const char*>(amount_.data()), static_cast<std::streamsize>(amount_.size() * sizeof(double)));
  out.write(reinterpret_cast<const char*>(ks_sum_.data()), static_cast<std::streamsize>(ks_sum_.size() * sizeof(double)));
}

void PaintBuffer::load(std::istream& in) {
  std::uint32_t header[3] = {};
  in.read(reinterpret_cast<char*>(header), sizeof header);
  if (!in || header[0] != kMagic || header[1] != static_cast<std::uint32_t>(raster_.width_px) ||
      header[2] != static_cast<std::uint32_t>(raster_.height_px))
    throw RuntimeFailure("checkpoint: paint buffer does not match the canvas (" + std::to_string(raster_.width_px) +
                         "x" + std::to_string(raster_.height_px) + " texels)");
  in.read(reinterpret_cast<char*>(amount_.data()), static_cast<std::streamsize>(amount_.size() * sizeof(double)));
  in.read(reinterpret_cast<char*>(ks_sum_.data()), static_cast<std::streamsize>(ks_sum_.size() * sizeof(double)));
  if (!in) throw RuntimeFailure("checkpoint: paint buffer truncated");
  dirty_ = rgb8_stale_ = {0, 0, raster_.width_px, raster_.height_px};
}

}  // namespace sfrida::sim
