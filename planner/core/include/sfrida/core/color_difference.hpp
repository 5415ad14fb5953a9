#pragma once
/// Color difference: CIEDE2000 (CIE 142-2001; Sharma, Wu & Dalal 2005).
#include "sfrida/core/color.hpp"

namespace sfrida {

/// Parametric weights of CIEDE2000 (1, 1, 1 for reference conditions).
struct Ciede2000Weights {
  double kL{1.0}, kC{1.0}, kH{1.0};
};

/// CIEDE2000 color difference ΔE00 between two CIELAB colors (unitless,
/// >= 0, symmetric in its arguments).
double ciede2000(const Lab& lab1, const Lab& lab2, const Ciede2000Weights& weights = {});

/// CIEDE2000 between two sRGB colors (each converted to CIELAB, D65).
double ciede2000(const Rgb& rgb1, const Rgb& rgb2);

}  // namespace sfrida
