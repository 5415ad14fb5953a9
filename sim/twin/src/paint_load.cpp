#include "sfrida/twin/paint_load.hpp"

#include <cstring>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <istream>
#include <ostream>

#include "sfrida/core/error.hpp"

namespace sfrida::sim {

BrushLoad::BrushLoad(int bristles, double capacity, const PaintParams& params)
    : loads_(static_cast<std::size_t>(std::max(bristles, 0))),
      capacity_(capacity / std::max(bristles, 1)),
      params_(params) {}

double BrushLoad::total_volume() const {
  double v = 0.0;
  for (const auto& b : loads_) v += b.volume;
  return v;
}

Rgb BrushLoad::mean_color() const {
  if (total_volume() <= 0.0) return {1.0, 1.0, 1.0};
  return rgb_from_ks(mean_ks());
}

double BrushLoad::fill() const {
  const double cap = capacity_ * static_cast<double>(loads_.size());
  return cap > 0.0 ? std::clamp(total_volume() / cap, 0.0, 1.0) : 0.0;
}

KsColor BrushLoad::mean_ks() const {
  KsColor sum{};
  double v = 0.0;
  for (const auto& b : loads_) {
    for (int c = 0; c < 3; ++c) sum[c] += b.volume * b.ks[c];
    v += b.volume;
  }
  if (v <= 0.0) return {};
  for (auto& s : sum) s /= v;
  return sum;
}

void BrushLoad::take(double volume) {
  const double total = total_volume();
  if (!(volume > 0.0) || total <= 0.0) return;
  const double keep = std::max(1.0 - volume / total, 0.0);
  for (auto& b : loads_) b.volume *= keep;
}

void BrushLoad::receive(double volume, const KsColor& ks) {
  if (!(volume > 0.0) || loads_.empty()) return;
  const double share = volume / static_cast<double>(loads_.size());
  for (auto& b : loads_) {
    b.ks = mix_ks(b.ks, b.volume, ks, share);
    b.volume += share;
  }
}

void BrushLoad::reload(int k, const KsColor& ks, double dt) {
  BristleLoad& b = loads_[static_cast<std::size_t>(k)];
  const double add = (capacity_ - b.volume) * (1.0 - std::exp(-params_.reload_rate * dt));
  if (add <= 0.0) return;
  b.ks = mix_ks(b.ks, b.volume, ks, add);
  b.volume += add;
}

void BrushLoad::rinse(int k, double dt) { loads_[static_cast<std::size_t>(k)].volume *= std::exp(-params_.water_rate * dt); }

void BrushLoad::wipe(int k, double dt) { loads_[static_cast<std::size_t>(k)].volume *= std::exp(-params_.rag_rate * dt); }

void BrushLoad::save(std::ostream& out) const {
  const std::uint32_t n = static_cast<std::uint32_t>(loads_.size());
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  for (const auto& b : loads_) {
    out.write(reinterpret_cast<const char*>(&b.volume), sizeof b.volume);
    out.write(reinterpret_cast<const char*>(b.ks.data()), sizeof(double) * 3);
  }
}

std::size_t BrushLoad::saved_size() const { return sizeof(std::uint32_t) + loads_.size() * 4 * sizeof(double); }

void BrushLoad::check_saved(std::string_view saved) const {
  std::uint32_t n = 0;
  if (saved.size() < saved_size()) throw RuntimeFailure("checkpoint: bristle loads truncated");
  std::memcpy(&n, saved.data(), sizeof n);
  if (n != loads_.size()) throw RuntimeFailure("checkpoint: bristle loads do not match the brush");
}

void BrushLoad::load(std::istream& in) {
  std::uint32_t n = 0;
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  if (!in || n != loads_.size()) throw RuntimeFailure("checkpoint: bristle loads do not match the brush");
  for (auto& b : loads_) {
    in.read(reinterpret_cast<char*>(&b.volume), sizeof b.volume);
    in.read(reinterpret_cast<char*>(b.ks.data()), sizeof(double) * 3);
  }
  if (!in) throw RuntimeFailure("checkpoint: bristle loads truncated");
}

}  // namespace sfrida::sim
