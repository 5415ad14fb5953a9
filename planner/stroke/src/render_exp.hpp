#pragma once
// Private to the renderer: e^x in plain arithmetic, so that a loop calling it
// vectorises and gives the same bits in its vector and scalar forms. The
// C library's exp is a call the compiler cannot vectorise, and its vector
// variants (libmvec) round differently from the scalar one; the renderer
// calls exp twice per painted pixel (the soft edge and the paint load).
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

namespace sfrida::planner::detail {

/// Taylor coefficients of e^r, 1 / k! for k = 13 down to 0 (Horner's order).
inline constexpr std::array<double, 14> kExpTaylor = {
    1.6059043836821613e-10,
    2.08767569878681e-09,
    2.505210838544172e-08,
    2.755731922398589e-07,
    2.7557319223985893e-06,
    2.48015873015873e-05,
    0.0001984126984126984,
    0.001388888888888889,
    0.008333333333333333,
    0.041666666666666664,
    0.16666666666666666,
    0.5,
    1.0,
    1.0,
};

/// e^x for x in [-700, 700] (clamped there: the renderer's arguments lie
/// well inside, and the clamp keeps every result a normal number), within
/// 2 ulp of the correctly rounded value (render_test checks against
/// std::exp). Cody & Waite's reduction x = n ln2 + r, |r| <= ln2 / 2, with
/// ln 2 split into a high part whose products with n are exact and a low
/// part (the split of fdlibm's e_exp.c); e^r by its Taylor series to degree
/// 13 (remainder below 1e-17); 2^n built in the exponent bits. No fused
/// multiply-add: each operation rounds as IEEE 754 says, in every form.
inline double exp_reproducible(double x) {
  constexpr double kLog2e = 1.4426950408889634;     // 1 / ln 2
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 0x3fe62e42fee00000
  constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln 2 - kLn2Hi
  // Adding 1.5 * 2^52 rounds a double of magnitude below 2^51 to an integer,
  // which then sits in the low bits of the sum.
  constexpr double kShift = 6755399441055744.0;
  x = x < -700.0 ? -700.0 : (700.0 < x ? 700.0 : x);  // std::clamp on values (if-converts; its references may not)
  const double shifted = x * kLog2e + kShift;
  const double n = shifted - kShift;
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;
  double p = kExpTaylor[0];
  for (std::size_t i = 1; i < kExpTaylor.size(); ++i) p = p * r + kExpTaylor[i];
  // 2^n: n + 1023 in the exponent field. The low 52 bits of `shifted` are
  // 2^51 + n; the shift drops everything above the exponent field.
  const std::uint64_t scale_bits = (std::bit_cast<std::uint64_t>(shifted) + 1023u) << 52;
  return p * std::bit_cast<double>(scale_bits);
}

}  // namespace sfrida::planner::detail
