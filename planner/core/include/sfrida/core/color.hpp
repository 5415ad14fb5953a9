#pragma once
/// Colors: sRGB triples in [0, 1] (as in every file), CIE XYZ (D65) and CIELAB.
#include <array>

namespace sfrida {

/// An sRGB color, each channel in [0, 1].
struct Rgb {
  double r{}, g{}, b{};
  bool operator==(const Rgb&) const = default;
  double& operator[](int i) { return i == 0 ? r : (i == 1 ? g : b); }
  double operator[](int i) const { return i == 0 ? r : (i == 1 ? g : b); }
};

/// CIELAB (D65 white), L in [0, 100].
struct Lab {
  double L{}, a{}, b{};
  bool operator==(const Lab&) const = default;
};

/// sRGB transfer function and its inverse, per channel.
double srgb_to_linear(double c);
double linear_to_srgb(double c);

Lab rgb_to_lab(const Rgb& rgb);
Rgb lab_to_rgb(const Lab& lab);  ///< clamped to the sRGB gamut

/// The three channels clamped to [0, 1].
Rgb clamp01(const Rgb& rgb);

}  // namespace sfrida
