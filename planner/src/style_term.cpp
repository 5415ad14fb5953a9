#include "sfrida/planner/style_term.hpp"

#include <cmath>

#include "image_filters.hpp"
#include "sfrida/planner/lab_image.hpp"

namespace sfrida {
namespace {

using detail::Map;
constexpr double kRectEps = 1e-3;
constexpr double kGramEps = 1e-12;
constexpr int kFilters = 5;

// The bank on one scale: blur (sigma 1) then d/dx, d/dy, d2/dx2, d2/dy2,
// d2/dxdy; first derivatives x2 so both orders have similar magnitudes at
// a step edge.
struct Scale {
  int w{}, h{};
  Map y;                              // the lightness map at this scale
  Map blurred;
  std::array<Map, kFilters> response;
};

void filter_bank(Scale& s) {
  s.blurred = detail::blur(s.y, s.w, s.h, 1.0);
  Map dx = detail::diff_x(s.blurred, s.w, s.h);
  s.response[0] = dx;
  s.response[1] = detail::diff_y(s.blurred, s.w, s.h);
  s.response[2] = detail::diff_xx(s.blurred, s.w, s.h);
  s.response[3] = detail::diff_yy(s.blurred, s.w, s.h);
  s.response[4] = detail::diff_y(dx, s.w, s.h);
  for (int f = 0; f < 2; ++f)
    for (double& v : s.response[f]) v *= 2.0;
}

// `dblurred` (may be empty): gradient reaching the blurred map from the next,
// coarser scale, which is built from it.
Map filter_bank_backward(const Scale& s, const std::array<Map, kFilters>& g, const Map& dblurred) {
  std::array<Map, kFilters> gs = g;
  for (int f = 0; f < 2; ++f)
    for (double& v : gs[f]) v *= 2.0;
  Map gdx = gs[0];
  const Map from_xy = detail::diff_y_backward(gs[4], s.w, s.h);
  for (std::size_t i = 0; i < gdx.size(); ++i) gdx[i] += from_xy[i];
  Map gb = detail::diff_x_backward(gdx, s.w, s.h);
  const Map a = detail::diff_y_backward(gs[1], s.w, s.h);
  const Map b = detail::diff_xx_backward(gs[2], s.w, s.h);
  const Map c = detail::diff_yy_backward(gs[3], s.w, s.h);
  for (std::size_t i = 0; i < gb.size(); ++i) gb[i] += a[i] + b[i] + c[i] + (dblurred.empty() ? 0.0 : dblurred[i]);
  return detail::blur_backward(gb, s.w, s.h, 1.0);
}

double rect_pos(double r) { return 0.5 * (r + std::sqrt(r * r + kRectEps * kRectEps)); }
double rect_pos_d(double r) { return 0.5 * (1.0 + r / std::sqrt(r * r + kRectEps * kRectEps)); }

struct Pass {
  std::shared_ptr<const LabImage> lab;
  std::array<Scale, kStyleScales> scales;
  StyleStatistics stats;
};

Pass forward(const Image& image) {
  Pass p;
  p.lab = to_lab_image_shared(image);
  Map y(p.lab->L.size());
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = p.lab->L[i] / 100.0;
  int w = image.width, h = image.height;
  for (int s = 0; s < kStyleScales; ++s) {
    if (s > 0) {
      // The blurred map of the finer scale, so the pyramid does not alias.
      y = detail::downsample2(p.scales[s - 1].blurred, w, h);
      w /= 2;
      h /= 2;
    }
    Scale& sc = p.scales[s];
    sc.w = w;
    sc.h = h;
    sc.y = y;
    filter_bank(sc);
    auto& G = p.stats.gram[s];
    const std::size_t n = sc.y.size();
    std::array<double, kStyleChannels> f{};
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < kFilters; ++k) {
        const double r = sc.response[k][i];
        f[2 * k] = rect_pos(r);
        f[2 * k + 1] = rect_pos(-r);
      }
      for (int a = 0; a < kStyleChannels; ++a)
        for (int b = a; b < kStyleChannels; ++b) G[a * kStyleChannels + b] += f[a] * f[b];
    }
    for (int a = 0; a < kStyleChannels; ++a)
      for (int b = a; b < kStyleChannels; ++b) {
        G[a * kStyleChannels + b] /= static_cast<double>(n);
        G[b * kStyleChannels + a] = G[a * kStyleChannels + b];
      }
  }
  const std::size_t n = p.lab->pixels();
  std::array<const std::vector<double>*, 3> ch = {&p.lab->L, &p.lab->a, &p.lab->b};
  for (int c = 0; c < 3; ++c) {
    double s = 0.0, ss = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double v = (*ch[c])[i] / 100.0;
      s += v;
      ss += v * v;
    }
    const double m = s / n;
    p.stats.colour[c] = m;
    p.stats.colour[3 + c] = std::sqrt(std::max(0.0, ss / n - m * m) + 1e-8);
  }
  return p;
}

double gram_norm2(const StyleStatistics& st) {
  double s = kGramEps;
  for (const auto& g : st.gram)
    for (double v : g) s += v * v;
  return s;
}

}  // namespace

StyleStatistics style_statistics(const Image& image) { return forward(image).stats; }

double texture_distance(const StyleStatistics& a, const StyleStatistics& b) {
  // One normaliser for all scales: a scale where the style has almost no
  // energy must not dominate the distance.
  double diff = 0.0, norm = kGramEps;
  for (int s = 0; s < kStyleScales; ++s)
    for (int k = 0; k < kStyleChannels * kStyleChannels; ++k) {
      diff += (a.gram[s][k] - b.gram[s][k]) * (a.gram[s][k] - b.gram[s][k]);
      norm += b.gram[s][k] * b.gram[s][k];
    }
  return diff / norm;
}

double colour_distance(const StyleStatistics& a, const StyleStatistics& b) {
  double d = 0.0;
  for (int k = 0; k < 6; ++k) d += (a.colour[k] - b.colour[k]) * (a.colour[k] - b.colour[k]);
  return d;
}

StyleTerm::StyleTerm(const Image& style) : target_(style_statistics(style)) {}

double StyleTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image) const {
  Pass p = forward(painting);
  const double loss = texture_distance(p.stats, target_) + colour_distance(p.stats, target_);
  // Texture: back through the Gram matrices, rectifiers, filters and pyramid.
  Map dy_total;
  for (int s = kStyleScales - 1; s >= 0; --s) {
    const Scale& sc = p.scales[s];
    const auto& G = p.stats.gram[s];
    const double inv = 1.0 / gram_norm2(target_);
    // d/dG of |G - T|^2 / |T|^2, then dG_ab/dF: G = F^T F / n (symmetric).
    std::array<double, kStyleChannels * kStyleChannels> dG{};
    for (int k = 0; k < kStyleChannels * kStyleChannels; ++k) dG[k] = 2.0 * (G[k] - target_.gram[s][k]) * inv;
    const std::size_t n = sc.y.size();
    std::array<Map, kFilters> dresp;
    for (auto& m : dresp) m.assign(n, 0.0);
    std::array<double, kStyleChannels> f{}, df{};
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < kFilters; ++k) {
        const double r = sc.response[k][i];
        f[2 * k] = rect_pos(r);
        f[2 * k + 1] = rect_pos(-r);
      }
      for (int a = 0; a < kStyleChannels; ++a) {
        double acc = 0.0;
        for (int b = 0; b < kStyleChannels; ++b) acc += dG[a * kStyleChannels + b] * f[b];
        df[a] = 2.0 * acc / static_cast<double>(n);
      }
      for (int k = 0; k < kFilters; ++k) {
        const double r = sc.response[k][i];
        dresp[k][i] = df[2 * k] * rect_pos_d(r) - df[2 * k + 1] * rect_pos_d(-r);
      }
    }
    // dy_total holds the gradient on this scale's blurred map from the coarser one.
    Map dy = filter_bank_backward(sc, dresp, dy_total);
    dy_total = s > 0 ? detail::downsample2_backward(dy, p.scales[s - 1].w, p.scales[s - 1].h) : std::move(dy);
  }
  // Colour statistics.
  const std::size_t n = p.lab->pixels();
  std::array<const std::vector<double>*, 3> ch = {&p.lab->L, &p.lab->a, &p.lab->b};
  std::array<Map, 3> dlab;
  for (int c = 0; c < 3; ++c) {
    dlab[c].assign(n, 0.0);
    const double m = p.stats.colour[c], sd = p.stats.colour[3 + c];
    const double gm = 2.0 * (m - target_.colour[c]);
    const double gs = 2.0 * (sd - target_.colour[3 + c]);
    for (std::size_t i = 0; i < n; ++i) {
      const double v = (*ch[c])[i] / 100.0;
      dlab[c][i] = (gm / n + gs * (v - m) / (n * sd)) / 100.0;
    }
  }
  for (std::size_t i = 0; i < n; ++i) dlab[0][i] += dy_total[i] / 100.0;
  lab_backward(*p.lab, dlab[0], dlab[1], dlab[2], scale, grad_image);
  return loss;
}

}  // namespace sfrida
