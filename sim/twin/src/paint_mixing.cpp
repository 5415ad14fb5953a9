#include "sfrida/twin/paint_mixing.hpp"

#include <algorithm>
#include <cmath>

namespace sfrida::sim {

KsColor ks_from_rgb(const Rgb& c) {
  KsColor ks{};
  for (int i = 0; i < 3; ++i) {
    const double r = std::clamp(srgb_to_linear(std::clamp(c[i], 0.0, 1.0)), kMinReflectance, kMaxReflectance);
    ks[i] = (1.0 - r) * (1.0 - r) / (2.0 * r);
  }
  return ks;
}

double reflectance_from_ks(double ks) {
  const double k = std::max(ks, 0.0);
  // Inverse of K/S = (1-R)^2/(2R): the root in [0, 1].
  return 1.0 + k - std::sqrt(k * k + 2.0 * k);
}

Rgb rgb_from_ks(const KsColor& ks) {
  Rgb c{};
  for (int i = 0; i < 3; ++i) c[i] = std::clamp(linear_to_srgb(reflectance_from_ks(ks[i])), 0.0, 1.0);
  return c;
}

KsColor mix_ks(const KsColor& ks1, double a1, const KsColor& ks2, double a2) {
  const double total = a1 + a2;
  if (total <= 0.0) return ks1;
  KsColor out{};
  for (int i = 0; i < 3; ++i) out[i] = (a1 * ks1[i] + a2 * ks2[i]) / total;
  return out;
}

}  // namespace sfrida::sim
