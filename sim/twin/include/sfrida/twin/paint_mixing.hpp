#pragma once
/// Subtractive paint mixing: the single-constant Kubelka–Munk model applied per
/// sRGB channel (docs/twin.md, "Paint"). A paint is described by its K/S ratio
/// per channel; mixtures add K/S in proportion to the amounts mixed.
#include <array>

#include "sfrida/core/color.hpp"

namespace sfrida::sim {

/// K/S per linear-RGB channel, each >= 0 (0 is white, large is dark).
using KsColor = std::array<double, 3>;

/// Smallest and largest linear reflectance a paint may have (keeps K/S finite).
inline constexpr double kMinReflectance = 1e-3;
inline constexpr double kMaxReflectance = 1.0 - 1e-6;

/// K/S of a masstone (infinitely thick) layer of sRGB color `c`:
/// R = srgb_to_linear(c), K/S = (1 - R)^2 / (2 R).
KsColor ks_from_rgb(const Rgb& c);

/// Masstone reflectance of K/S: R = 1 + K/S - sqrt((K/S)^2 + 2 K/S), as sRGB.
Rgb rgb_from_ks(const KsColor& ks);

/// Linear reflectance of one channel's K/S.
double reflectance_from_ks(double ks);

/// Mixture of amount `a1` of ks1 and `a2` of ks2 (amounts >= 0, not both 0).
KsColor mix_ks(const KsColor& ks1, double a1, const KsColor& ks2, double a2);

}  // namespace sfrida::sim
