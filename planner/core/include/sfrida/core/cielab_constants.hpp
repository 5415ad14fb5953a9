#pragma once
/// The constants of sRGB -> CIE XYZ -> CIELAB shared by the image-wide
/// conversions (lab_image.cpp, the guidance frame); color.cpp writes the same
/// matrix out for single colors.

namespace sfrida::cielab {

/// IEC 61966-2-1 sRGB primaries to CIE XYZ (linear RGB in [0, 1]).
inline constexpr double kSrgbToXyz[3][3] = {{0.4124564, 0.3575761, 0.1804375},
                                            {0.2126729, 0.7151522, 0.0721750},
                                            {0.0193339, 0.1191920, 0.9503041}};
/// D65 reference white (CIE 1931 2 degrees), the sRGB white point.
inline constexpr double kD65White[3] = {0.95047, 1.0, 1.08883};
/// CIELAB's break point of f(t): t > kDelta^3 takes the cube root.
inline constexpr double kDelta = 6.0 / 29.0;

}  // namespace sfrida::cielab
