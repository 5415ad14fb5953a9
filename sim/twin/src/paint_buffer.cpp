#include "sfrida/twin/paint_buffer.hpp"

#include <algorithm>
#include <cstring>
#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "sfrida/core/error.hpp"

namespace sfrida::sim {
namespace {

constexpr std::uint32_t kMagic = 0x53465044;  // "SFPD": wet over a fixed-point dry layer (v3 of the buffer)
// The dry amount's unit: 1/1024 coat (a texel's film is ~0.1-1 coat a stroke).
constexpr double kDryAmountScale = 1024.0;

std::uint16_t unit_to_u16(double x) { return static_cast<std::uint16_t>(std::lround(std::clamp(x, 0.0, 1.0) * 65535.0)); }

/// SplitMix64: a well-mixed 64-bit hash (deterministic grain).
std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double lattice(std::uint64_t seed, int i, int j) {
  const std::uint64_t h = mix64(seed ^ mix64((static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32) |
                                             static_cast<std::uint32_t>(j)));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

/// Value noise on a lattice of `cell` texels, bilinear between the nodes.
double value_noise(std::uint64_t seed, int u, int v, int cell) {
  const int i = u / cell, j = v / cell;
  const double fx = (u % cell + 0.5) / cell, fy = (v % cell + 0.5) / cell;
  const double a = lattice(seed, i, j), b = lattice(seed, i + 1, j);
  const double c = lattice(seed, i, j + 1), d = lattice(seed, i + 1, j + 1);
  return (1 - fy) * ((1 - fx) * a + fx * b) + fy * ((1 - fx) * c + fx * d);
}

// The grain: weave-sized bumps (1 mm at 0.25 mm texels) with finer noise on
// top, docs/twin.md#paint-transfer. Values are ranked so the grain is uniform
// in [0, 1): a film of fraction x of the tooth depth covers fraction x of texels.
std::vector<float> canvas_tooth(int width, int height, std::uint64_t seed) {
  const std::size_t n = static_cast<std::size_t>(width) * height;
  std::vector<std::pair<double, std::size_t>> raw(n);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * width + u;
      raw[i] = {0.6 * value_noise(seed, u, v, 4) + 0.3 * value_noise(seed + 1, u, v, 2) + 0.1 * lattice(seed + 2, u, v), i};
    }
  std::sort(raw.begin(), raw.end());
  std::vector<float> tooth(n);
  for (std::size_t r = 0; r < n; ++r) tooth[raw[r].second] = static_cast<float>(static_cast<double>(r) / static_cast<double>(n));
  return tooth;
}

template <class T>
void write_vector(std::ostream& out, const std::vector<T>& v) {
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
void read_vector(std::istream& in, std::vector<T>& v) {
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}

}  // namespace

PaintBuffer::PaintBuffer(const CanvasSize& canvas, double texel_size, double hiding, std::uint64_t tooth_seed)
    : raster_(CanvasRaster::with_width(canvas, static_cast<int>(std::lround(canvas.width / texel_size)))),
      hiding_(hiding) {
  if (!(texel_size > 0.0) || raster_.width_px < 1 || raster_.height_px < 1)
    throw InputError("paint", "texel_size", "must give at least one texel");
  const std::size_t n = static_cast<std::size_t>(raster_.width_px) * raster_.height_px;
  wet_amount_.assign(n, 0.0);
  wet_ks_sum_.assign(3 * n, 0.0);
  wet_since_.assign(n, 0.0);
  dry_amount_.assign(n, 0);
  dry_alpha_.assign(n, 0);
  dry_color_.assign(3 * n, 0);
  tooth_ = canvas_tooth(raster_.width_px, raster_.height_px, tooth_seed);
  rgb8_.assign(3 * n, 255);
}

double PaintBuffer::texel_area() const {
  const double s = 1.0 / raster_.scale();
  return s * s;
}

KsColor PaintBuffer::wet_ks(std::size_t i) const {
  KsColor k{};
  const double a = wet_amount_[i];
  if (a <= 0.0) return k;
  for (int c = 0; c < 3; ++c) k[c] = wet_ks_sum_[3 * i + c] / a;
  return k;
}

void PaintBuffer::touch(int u, int v) {
  const TexelRect t{u, v, u + 1, v + 1};
  dirty_ = unite(dirty_, t);
  rgb8_stale_ = unite(rgb8_stale_, t);
}

void PaintBuffer::set_wet(int u, int v, double amount, const KsColor& ks, double now) {
  const std::size_t i = index(u, v);
  wet_amount_[i] = std::max(amount, 0.0);
  for (int c = 0; c < 3; ++c) wet_ks_sum_[3 * i + c] = wet_amount_[i] * ks[c];
  wet_since_[i] = now;
  wet_ = unite(wet_, {u, v, u + 1, v + 1});
  touch(u, v);
}

void PaintBuffer::dry(double before) {
  if (wet_.empty()) return;
  TexelRect still_wet{};
  for (int v = wet_.v0; v < wet_.v1; ++v)
    for (int u = wet_.u0; u < wet_.u1; ++u) {
      const std::size_t i = index(u, v);
      const double a = wet_amount_[i];
      if (a <= 0.0) continue;
      if (wet_since_[i] >= before) {
        still_wet = unite(still_wet, {u, v, u + 1, v + 1});
        continue;
      }
      dry_texel(u, v);
    }
  wet_ = still_wet;
}

void PaintBuffer::composite_wet_into_dry(std::size_t i) {
  const double a = wet_amount_[i];
  if (a <= 0.0) return;
  // The wet film becomes a dry layer over what was there: "over" compositing.
  const double o = 1.0 - std::exp(-hiding_ * a);
  for (int c = 0; c < 3; ++c) {
    const double paint = reflectance_from_ks(wet_ks_sum_[3 * i + c] / a);
    dry_color_[3 * i + c] = unit_to_u16(o * paint + (1.0 - o) * dry_color(3 * i + c));
    wet_ks_sum_[3 * i + c] = 0.0;
  }
  dry_alpha_[i] = unit_to_u16(o + (1.0 - o) * dry_alpha(i));
  const double coats = static_cast<double>(dry_amount_[i]) + std::round(a * kDryAmountScale);
  dry_amount_[i] = static_cast<std::uint32_t>(std::min(coats, 4294967295.0));
  wet_amount_[i] = 0.0;
  wet_since_[i] = 0.0;  // dry: no time of its own (and the checkpoint compresses)
}

void PaintBuffer::dry_texel(int u, int v) {
  // Drying keeps the colour but for the fixed point's rounding, which can
  // move a displayed 8-bit value by one: such a texel is shown anew, so that
  // what is shown is always the state's (a resumed run shows its loaded
  // state afresh, and must show what the uninterrupted run shows).
  const std::size_t i = index(u, v);
  const double* ground = ground_.empty() ? nullptr : &ground_[3 * i];
  unsigned char before[6], after[6];
  texel_over(i, nullptr, before);
  if (ground != nullptr) texel_over(i, ground, before + 3);
  composite_wet_into_dry(i);
  texel_over(i, nullptr, after);
  if (ground != nullptr) texel_over(i, ground, after + 3);
  if (std::memcmp(before, after, ground != nullptr ? 6 : 3) != 0) touch(u, v);
}

void PaintBuffer::bury_wet(int u, int v) {
  composite_wet_into_dry(index(u, v));
  touch(u, v);
}

double PaintBuffer::amount(int u, int v) const {
  const std::size_t i = index(u, v);
  return wet_amount_[i] + dry_amount_[i] / kDryAmountScale;
}

double PaintBuffer::coverage(int u, int v) const {
  const std::size_t i = index(u, v);
  const double o = 1.0 - std::exp(-hiding_ * wet_amount_[i]);
  return 1.0 - (1.0 - o) * (1.0 - dry_alpha(i));
}

double PaintBuffer::total_volume() const {
  double sum = 0.0;
  std::uint64_t dry = 0;
  for (std::size_t i = 0; i < wet_amount_.size(); ++i) {
    sum += wet_amount_[i];
    dry += dry_amount_[i];
  }
  return (sum + static_cast<double>(dry) / kDryAmountScale) * texel_area();
}

void PaintBuffer::texel_over(std::size_t i, const double* ground, unsigned char out[3]) const {
  static constexpr double kWhite[3] = {1.0, 1.0, 1.0};
  if (ground == nullptr) ground = kWhite;
  const double a = wet_amount_[i];
  const double opacity = a > 0.0 ? 1.0 - std::exp(-hiding_ * a) : 0.0;
  for (int c = 0; c < 3; ++c) {
    const double under = dry_color(3 * i + c) + (1.0 - dry_alpha(i)) * ground[c];
    const double paint = a > 0.0 ? reflectance_from_ks(wet_ks_sum_[3 * i + c] / a) : 0.0;
    const double r = (1.0 - opacity) * under + opacity * paint;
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
    throw std::invalid_argument("PaintBuffer::set_ground: the ground must be " + std::to_string(raster_.width_px) +
                                " x " + std::to_string(raster_.height_px) + " texels");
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
  const int wet[4] = {wet_.u0, wet_.v0, wet_.u1, wet_.v1};
  out.write(reinterpret_cast<const char*>(wet), sizeof wet);
  write_vector(out, wet_amount_);
  write_vector(out, wet_ks_sum_);
  write_vector(out, wet_since_);
  write_vector(out, dry_amount_);
  write_vector(out, dry_alpha_);
  write_vector(out, dry_color_);
}

std::size_t PaintBuffer::saved_size() const {
  constexpr std::size_t kHeader = 3 * sizeof(std::uint32_t) + 4 * sizeof(int);
  return kHeader + sizeof(double) * (wet_amount_.size() + wet_ks_sum_.size() + wet_since_.size()) +
         sizeof(std::uint32_t) * dry_amount_.size() + sizeof(std::uint16_t) * (dry_alpha_.size() + dry_color_.size());
}

void PaintBuffer::check_saved(std::string_view saved) const {
  if (saved.size() < saved_size()) throw RuntimeFailure("checkpoint: paint buffer truncated");
  std::uint32_t header[3] = {};
  int wet[4] = {};
  std::memcpy(header, saved.data(), sizeof header);
  std::memcpy(wet, saved.data() + sizeof header, sizeof wet);
  if (header[0] != kMagic || header[1] != static_cast<std::uint32_t>(raster_.width_px) ||
      header[2] != static_cast<std::uint32_t>(raster_.height_px))
    throw RuntimeFailure("checkpoint: paint buffer does not match the canvas (" + std::to_string(raster_.width_px) +
                         "x" + std::to_string(raster_.height_px) + " texels)");
  const TexelRect w{wet[0], wet[1], wet[2], wet[3]};
  if (!w.empty() && !(0 <= w.u0 && w.u1 <= raster_.width_px && 0 <= w.v0 && w.v1 <= raster_.height_px))
    throw RuntimeFailure("checkpoint: paint buffer's wet region lies outside the canvas");
}

void PaintBuffer::load(std::istream& in) {
  std::uint32_t header[3] = {};
  in.read(reinterpret_cast<char*>(header), sizeof header);
  if (!in || header[0] != kMagic || header[1] != static_cast<std::uint32_t>(raster_.width_px) ||
      header[2] != static_cast<std::uint32_t>(raster_.height_px))
    throw RuntimeFailure("checkpoint: paint buffer does not match the canvas (" + std::to_string(raster_.width_px) +
                         "x" + std::to_string(raster_.height_px) + " texels)");
  int wet[4] = {};
  in.read(reinterpret_cast<char*>(wet), sizeof wet);
  // The wet rectangle bounds every loop over wet texels: it must lie in the raster.
  const TexelRect w{wet[0], wet[1], wet[2], wet[3]};
  if (!w.empty() && !(0 <= w.u0 && w.u1 <= raster_.width_px && 0 <= w.v0 && w.v1 <= raster_.height_px))
    throw RuntimeFailure("checkpoint: paint buffer's wet region lies outside the canvas");
  wet_ = {wet[0], wet[1], wet[2], wet[3]};
  read_vector(in, wet_amount_);
  read_vector(in, wet_ks_sum_);
  read_vector(in, wet_since_);
  read_vector(in, dry_amount_);
  read_vector(in, dry_alpha_);
  read_vector(in, dry_color_);
  if (!in) throw RuntimeFailure("checkpoint: paint buffer truncated");
  dirty_ = rgb8_stale_ = {0, 0, raster_.width_px, raster_.height_px};
}

}  // namespace sfrida::sim
