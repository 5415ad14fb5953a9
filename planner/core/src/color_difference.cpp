#include "sfrida/core/color_difference.hpp"

#include <cmath>
#include <numbers>

namespace sfrida {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double k25pow7 = 6103515625.0;  // 25^7

double pow7(double x) {
  const double x2 = x * x;
  return x2 * x2 * x2 * x;
}

// Hue angle in degrees, [0, 360); 0 for a neutral color (Sharma et al. eq. 4).
double hue_deg(double b, double a_prime) {
  if (b == 0.0 && a_prime == 0.0) return 0.0;
  double h = std::atan2(b, a_prime) / kDeg;
  if (h < 0.0) h += 360.0;
  return h;
}

}  // namespace

double ciede2000(const Lab& p, const Lab& q, const Ciede2000Weights& w) {
  // Step 1: a' with the G correction of the a axis near neutral.
  const double c1 = std::hypot(p.a, p.b), c2 = std::hypot(q.a, q.b);
  const double c_bar7 = pow7(0.5 * (c1 + c2));
  const double g = 0.5 * (1.0 - std::sqrt(c_bar7 / (c_bar7 + k25pow7)));
  const double a1 = (1.0 + g) * p.a, a2 = (1.0 + g) * q.a;
  const double cp1 = std::hypot(a1, p.b), cp2 = std::hypot(a2, q.b);
  const double h1 = hue_deg(p.b, a1), h2 = hue_deg(q.b, a2);

  // Step 2: differences. The hue difference takes the short way round and is
  // zero when either color is neutral (eq. 10).
  const double dL = q.L - p.L;
  const double dC = cp2 - cp1;
  const double cc = cp1 * cp2;
  double dh = 0.0;
  if (cc != 0.0) {
    dh = h2 - h1;
    if (dh > 180.0) dh -= 360.0;
    else if (dh < -180.0) dh += 360.0;
  }
  const double dH = 2.0 * std::sqrt(cc) * std::sin(0.5 * dh * kDeg);

  // Step 3: weighting functions around the means.
  const double L_bar = 0.5 * (p.L + q.L);
  const double C_bar = 0.5 * (cp1 + cp2);
  double h_bar = h1 + h2;  // the neutral case of eq. 14
  if (cc != 0.0) {
    if (std::abs(h1 - h2) <= 180.0) h_bar = 0.5 * (h1 + h2);
    else if (h1 + h2 < 360.0) h_bar = 0.5 * (h1 + h2 + 360.0);
    else h_bar = 0.5 * (h1 + h2 - 360.0);
  }
  const double t = 1.0 - 0.17 * std::cos((h_bar - 30.0) * kDeg) + 0.24 * std::cos(2.0 * h_bar * kDeg) +
                   0.32 * std::cos((3.0 * h_bar + 6.0) * kDeg) - 0.20 * std::cos((4.0 * h_bar - 63.0) * kDeg);
  const double d_theta = 30.0 * std::exp(-std::pow((h_bar - 275.0) / 25.0, 2.0));
  const double C_bar7 = pow7(C_bar);
  const double r_c = 2.0 * std::sqrt(C_bar7 / (C_bar7 + k25pow7));
  const double l50 = (L_bar - 50.0) * (L_bar - 50.0);
  const double s_l = 1.0 + 0.015 * l50 / std::sqrt(20.0 + l50);
  const double s_c = 1.0 + 0.045 * C_bar;
  const double s_h = 1.0 + 0.015 * C_bar * t;
  const double r_t = -std::sin(2.0 * d_theta * kDeg) * r_c;

  const double tl = dL / (w.kL * s_l), tc = dC / (w.kC * s_c), th = dH / (w.kH * s_h);
  return std::sqrt(tl * tl + tc * tc + th * th + r_t * tc * th);
}

double ciede2000(const Rgb& rgb1, const Rgb& rgb2) { return ciede2000(rgb_to_lab(rgb1), rgb_to_lab(rgb2)); }

}  // namespace sfrida
