#pragma once
// e^x in plain arithmetic, so that a loop calling it vectorises and gives
// the same bits in its vector and scalar forms. The C library's exp is a
// call the compiler cannot vectorise, and its vector variants (libmvec)
// round differently from the scalar one. The renderer calls it twice per
// painted pixel (the soft edge and the paint load), with a hand-written
// AVX2 form of the same operations; the colour goals of the guidance once
// per pixel and goal, in a loop the compiler vectorises.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

namespace sfrida::detail {

/// The constants of exp_reproducible, shared with the renderer's vector form
/// (planner/stroke/src/render.cpp, exp_avx2).
inline constexpr double kExpLimit = 700.0;                 ///< |x| is clamped to this
inline constexpr double kExpLog2e = 1.4426950408889634;    ///< 1 / ln 2
inline constexpr double kExpLn2Hi = 6.93147180369123816490e-01;  ///< 0x3fe62e42fee00000: n kExpLn2Hi is exact
inline constexpr double kExpLn2Lo = 1.90821492927058770002e-10;  ///< ln 2 - kExpLn2Hi
/// Adding 1.5 * 2^52 rounds a double of magnitude below 2^51 to an integer,
/// which then sits in the low bits of the sum.
inline constexpr double kExpShift = 6755399441055744.0;

/// Taylor coefficients of e^r: kExpTaylor[k] = 1 / k!, k = 0..13.
inline constexpr std::array<double, 14> kExpTaylor = {
    1.0,
    1.0,
    0.5,
    0.16666666666666666,
    0.041666666666666664,
    0.008333333333333333,
    0.001388888888888889,
    0.0001984126984126984,
    2.48015873015873e-05,
    2.7557319223985893e-06,
    2.755731922398589e-07,
    2.505210838544172e-08,
    2.08767569878681e-09,
    1.6059043836821613e-10,
};

/// sum_k kExpTaylor[k] r^k by Estrin's scheme: pairs a + b r, then pairs
/// of pairs with r^2, r^4 and r^8: a quarter of Horner's dependent steps,
/// so the loops that call it are not held up by one long chain. The vector
/// form (render.cpp, exp_avx2) runs the same sequence of operations.
inline double exp_taylor_estrin(double r) {
  const auto& c = kExpTaylor;
  const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const double q0 = c[0] + c[1] * r, q1 = c[2] + c[3] * r, q2 = c[4] + c[5] * r, q3 = c[6] + c[7] * r;
  const double q4 = c[8] + c[9] * r, q5 = c[10] + c[11] * r, q6 = c[12] + c[13] * r;
  const double s0 = q0 + q1 * r2, s1 = q2 + q3 * r2, s2 = q4 + q5 * r2;
  const double t0 = s0 + s1 * r4, t1 = s2 + q6 * r4;
  return t0 + t1 * r8;
}

/// e^x for x in [-700, 700] (clamped there: the callers' arguments lie
/// well inside, and the clamp keeps every result a normal number), within
/// 2 ulp of glibc's exp (planner_render_test checks). Cody & Waite's reduction
/// x = n ln2 + r, |r| <= ln2 / 2, with ln 2 split into a high part whose
/// products with n are exact and a low part (the split of fdlibm's
/// e_exp.c); e^r by its Taylor series to degree 13 (remainder below 1e-17),
/// by Estrin's scheme; 2^n built in the exponent bits. No fused
/// multiply-add: each operation rounds as IEEE 754 says, in every form.
inline double exp_reproducible(double x) {
  // std::clamp's tests, as two selections (which the compiler vectorises;
  // one nested one it leaves as branches).
  x = x < -kExpLimit ? -kExpLimit : x;
  x = kExpLimit < x ? kExpLimit : x;
  const double shifted = x * kExpLog2e + kExpShift;
  const double n = shifted - kExpShift;
  const double r = (x - n * kExpLn2Hi) - n * kExpLn2Lo;
  const double p = exp_taylor_estrin(r);
  // 2^n: n + 1023 in the exponent field. The low 52 bits of `shifted` are
  // 2^51 + n; the shift drops everything above the exponent field.
  const std::uint64_t scale_bits = (std::bit_cast<std::uint64_t>(shifted) + 1023u) << 52;
  return p * std::bit_cast<double>(scale_bits);
}

}  // namespace sfrida::detail
