#include "sfrida/guidance/image_descriptors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "guidance_buffers.hpp"
#include "sfrida/core/cpu_features.hpp"
#include "sfrida/core/exp_reproducible.hpp"
#include "sfrida/core/lane_sum.hpp"

namespace sfrida::planner {
namespace {

constexpr double kChromaEps = 1e-4;  // keeps C* differentiable at grey
constexpr double kGradEps = 1e-2;    // L*^2 units; smooths |grad| at flat regions
constexpr double kHueKappa = 2.5;    // von Mises concentration of the hue memberships
constexpr double kChromaHalf = 20.0; // chroma at which a hue counts half
// Hue angles in the a*b* plane [deg] of the prototype colors (sRGB red,
// orange-yellow, green, blue, purple measured in CIELAB).
constexpr std::array<double, 5> kHueDeg = {35.0, 90.0, 145.0, 275.0, 330.0};
constexpr int kFirstHue = static_cast<int>(Descriptor::hue_red);

constexpr int kHues = static_cast<int>(kHueDeg.size());

/// The unit vectors of the hue angles in the a*b* plane.
struct HueAxes {
  double x[kHues], y[kHues];
};

HueAxes hue_axes() {
  HueAxes h{};
  for (int k = 0; k < kHues; ++k) {
    h.x[k] = std::cos(kHueDeg[static_cast<std::size_t>(k)] * std::numbers::pi / 180.0);
    h.y[k] = std::sin(kHueDeg[static_cast<std::size_t>(k)] * std::numbers::pi / 180.0);
  }
  return h;
}

/// Per pixel of n: chroma C* = sqrt(a^2 + b^2 + eps), its slopes, and each
/// hue's membership sat(C*) exp(kappa (cos - 1)) (a von Mises factor on the
/// cosine to the hue's axis) with its slopes in a* and b*; the k-major maps
/// are 5 n long. Straight-line arithmetic (the project's exp), so that it
/// vectorises; compiled plain and AVX2, the same operations either way.
[[gnu::always_inline]] inline void chroma_and_hues_body(const double* __restrict A, const double* __restrict B,
                                                        std::size_t n, const HueAxes& axes, double* __restrict chroma,
                                                        double* __restrict dCa, double* __restrict dCb,
                                                        double* __restrict hue, double* __restrict hda,
                                                        double* __restrict hdb) {
  double ax[kHues], ay[kHues];
  for (int k = 0; k < kHues; ++k) {
    ax[k] = axes.x[k];
    ay[k] = axes.y[k];
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double a = A[i], b = B[i];
    const double C = std::sqrt(a * a + b * b + kChromaEps);
    const double inv_c = 1.0 / C;
    chroma[i] = C;
    const double ca = a * inv_c, cb = b * inv_c;
    dCa[i] = ca;
    dCb[i] = cb;
    const double inv_ch = 1.0 / (C + kChromaHalf);
    const double sat = C * inv_ch;
    const double dsat = kChromaHalf * inv_ch * inv_ch;
    for (int k = 0; k < kHues; ++k) {
      const double cosine = (a * ax[k] + b * ay[k]) * inv_c;
      const double cc = std::min(1.0, std::max(-1.0, cosine));
      const double e = sfrida::detail::exp_reproducible(kHueKappa * (cc - 1.0));
      const double de = kHueKappa * e;  // its slope in the cosine
      const double dcos_a = (ax[k] - cosine * ca) * inv_c;
      const double dcos_b = (ay[k] - cosine * cb) * inv_c;
      const std::size_t j = static_cast<std::size_t>(k) * n + i;
      hue[j] = sat * e;
      hda[j] = dsat * ca * e + sat * de * dcos_a;
      hdb[j] = dsat * cb * e + sat * de * dcos_b;
    }
  }
}

void chroma_and_hues_plain(const double* A, const double* B, std::size_t n, const HueAxes& axes, double* chroma,
                           double* dCa, double* dCb, double* hue, double* hda, double* hdb) {
  chroma_and_hues_body(A, B, n, axes, chroma, dCa, dCb, hue, hda, hdb);
}

[[gnu::target("avx2")]] void chroma_and_hues_avx2(const double* A, const double* B, std::size_t n, const HueAxes& axes,
                                                  double* chroma, double* dCa, double* dCb, double* hue, double* hda,
                                                  double* hdb) {
  chroma_and_hues_body(A, B, n, axes, chroma, dCa, dCb, hue, hda, hdb);
}

int block_size(int width) { return std::max(1, static_cast<int>(std::lround(width / 16.0))); }

// Orientation coherence (structure tensor per block; Bigun & Granlund 1987;
// Kass & Witkin 1987): C = sum_b sqrt((Jxx - Jyy)^2 + 4 Jxy^2) / sum_b (Jxx + Jyy),
// J_b = sum over the block's pixels of (gx^2, gy^2, gx gy). The tensor is
// accumulated in descriptors_forward's gradient loop; finish_coherence
// turns it into C and, in place, into dC/dJxx, dC/dJyy, dC/dJxy per block.
struct CoherenceBlocks {
  int bs{}, bw{}, bh{};
  std::size_t index(int u, int v) const { return 3 * (static_cast<std::size_t>(v / bs) * bw + u / bs); }
};
CoherenceBlocks coherence_blocks(int w, int h) {
  const int bs = block_size(w);
  return {bs, (w + bs - 1) / bs, (h + bs - 1) / bs};
}
double finish_coherence(std::vector<double>& t) {
  // L*^2 units: sqrt(x + eps^2) - eps keeps the root differentiable in flat
  // blocks and makes a flat block count 0 (so C is in [0, 1), 0 for a blank image).
  constexpr double kTensorEps = 1e-2;
  const std::size_t nb = t.size() / 3;
  double num = 0.0, den = 0.0;
  for (std::size_t b = 0; b < nb; ++b) {
    const double* J = t.data() + 3 * b;
    num += std::sqrt((J[0] - J[1]) * (J[0] - J[1]) + 4.0 * J[2] * J[2] + kTensorEps * kTensorEps) - kTensorEps;
    den += J[0] + J[1] + kTensorEps;
  }
  const double c = num / den;
  for (std::size_t b = 0; b < nb; ++b) {
    double* J = t.data() + 3 * b;
    const double a = std::sqrt((J[0] - J[1]) * (J[0] - J[1]) + 4.0 * J[2] * J[2] + kTensorEps * kTensorEps);
    const double dxx = ((J[0] - J[1]) / a - c) / den, dyy = (-(J[0] - J[1]) / a - c) / den, dxy = 4.0 * J[2] / a / den;
    J[0] = dxx;
    J[1] = dyy;
    J[2] = dxy;
  }
  return c;
}

}  // namespace

namespace detail {

void descriptors_forward(const LabImage& lab, DescriptorPass& p) {
  auto& d = p.d.values;
  d.fill(0.0);
  const int w = lab.width, h = lab.height;
  const std::size_t n = lab.pixels();
  const double inv_n = 1.0 / static_cast<double>(n);
  p.dCa.resize(n);
  p.dCb.resize(n);
  p.hda.resize(kHues * n);
  p.hdb.resize(kHues * n);
  p.ex.resize(n);
  p.ey.resize(n);
  p.qx.resize(n);
  p.qy.resize(n);
  p.hx.resize(n);
  p.hy.resize(n);
  p.cx.resize(n);
  p.cy.resize(n);
  p.chroma.resize(n);
  p.hue.resize(kHues * n);
  static const HueAxes axes = hue_axes();
  auto* chroma_and_hues = cpu_has_avx2() ? &chroma_and_hues_avx2 : &chroma_and_hues_plain;
  chroma_and_hues(lab.a.data(), lab.b.data(), n, axes, p.chroma.data(), p.dCa.data(), p.dCb.data(), p.hue.data(),
                  p.hda.data(), p.hdb.data());
  const double sl = lane_sum(lab.L), sll = lane_sum_of_squares(lab.L), sc = lane_sum(p.chroma);
  const double sa = lane_sum(lab.a), sb = lane_sum(lab.b);
  std::array<double, kHues> hue{};
  for (int k = 0; k < kHues; ++k)
    hue[static_cast<std::size_t>(k)] = lane_sum(std::span<const double>(p.hue).subspan(static_cast<std::size_t>(k) * n, n));
  const double mean_l = sl * inv_n;
  d[static_cast<int>(Descriptor::mean_lightness)] = mean_l;
  d[static_cast<int>(Descriptor::lightness_std)] = std::sqrt(std::max(0.0, sll * inv_n - mean_l * mean_l) + 1e-6);
  d[static_cast<int>(Descriptor::mean_chroma)] = sc * inv_n;
  d[static_cast<int>(Descriptor::mean_a)] = sa * inv_n;
  d[static_cast<int>(Descriptor::mean_b)] = sb * inv_n;
  for (int k = 0; k < 5; ++k) d[kFirstHue + k] = hue[k] * inv_n;

  // Edge density, diagonality and horizontality from forward differences
  // of L* (zero on the last column / row).
  double tv = 0.0, sp = 0.0, sq = 0.0, sh = 0.0;
  const double edge_scale = inv_n * w / 256.0;
  const CoherenceBlocks blocks = coherence_blocks(w, h);
  p.tensor.assign(3 * static_cast<std::size_t>(blocks.bw) * blocks.bh, 0.0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const double gx = u + 1 < w ? lab.L[i + 1] - lab.L[i] : 0.0;
      const double gy = v + 1 < h ? lab.L[i + w] - lab.L[i] : 0.0;
      double* J = p.tensor.data() + blocks.index(u, v);
      J[0] += gx * gx;
      J[1] += gy * gy;
      J[2] += gx * gy;
      const double g2 = gx * gx + gy * gy + kGradEps;
      const double gm = std::sqrt(g2);
      const double inv_gm = 1.0 / gm, inv_g2 = inv_gm * inv_gm;
      tv += gm;
      const double P = 4.0 * gx * gx * gy * gy * inv_g2;
      sp += P;
      sq += g2;
      sh += gy * gy - gx * gx;
      p.ex[i] = edge_scale * gx * inv_gm;
      p.ey[i] = edge_scale * gy * inv_gm;
      // dP/dgx and dP/dgy; the quotient rule of sum P / sum Q is applied below.
      p.qx[i] = 8.0 * gx * gy * gy * inv_g2 - 8.0 * gx * gx * gx * gy * gy * inv_g2 * inv_g2;
      p.qy[i] = 8.0 * gy * gx * gx * inv_g2 - 8.0 * gy * gy * gy * gx * gx * inv_g2 * inv_g2;
    }
  d[static_cast<int>(Descriptor::edge_density)] = tv * edge_scale;
  d[static_cast<int>(Descriptor::diagonality)] = sp / sq;
  const double horiz = sh / sq;
  d[static_cast<int>(Descriptor::horizontality)] = horiz;
  d[static_cast<int>(Descriptor::coherence)] = finish_coherence(p.tensor);
  const double inv_sq = 1.0 / sq, two_sp_sq2 = sp * 2.0 * inv_sq * inv_sq;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const double gx = u + 1 < w ? lab.L[i + 1] - lab.L[i] : 0.0;
      const double gy = v + 1 < h ? lab.L[i + w] - lab.L[i] : 0.0;
      p.qx[i] = p.qx[i] * inv_sq - two_sp_sq2 * gx;
      p.qy[i] = p.qy[i] * inv_sq - two_sp_sq2 * gy;
      p.hx[i] = (-2.0 * gx - horiz * 2.0 * gx) * inv_sq;
      p.hy[i] = (2.0 * gy - horiz * 2.0 * gy) * inv_sq;
      const double* D = p.tensor.data() + blocks.index(u, v);
      p.cx[i] = 2.0 * gx * D[0] + gy * D[2];
      p.cy[i] = 2.0 * gy * D[1] + gx * D[2];
    }

  const int bs = block_size(w);
  const int bw = std::max(1, w / bs), bh = std::max(1, h / bs);
  const std::size_t nb = static_cast<std::size_t>(bw) * bh;
  p.block_dm.resize(nb);
  p.block_inv.resize(nb);
  double bm = 0.0, bmm = 0.0;
  for (int by = 0; by < bh; ++by)
    for (int bx = 0; bx < bw; ++bx) {
      double s = 0.0;
      int cnt = 0;
      for (int v = by * bs; v < std::min(h, (by + 1) * bs); ++v)
        for (int u = bx * bs; u < std::min(w, (bx + 1) * bs); ++u, ++cnt) s += lab.L[static_cast<std::size_t>(v) * w + u];
      const double m = s / cnt;
      const std::size_t k = static_cast<std::size_t>(by) * bw + bx;
      p.block_dm[k] = m;  // the mean for now
      p.block_inv[k] = 1.0 / cnt;
      bm += m;
      bmm += m * m;
    }
  const double dnb = static_cast<double>(nb);
  bm /= dnb;
  const double sd = std::sqrt(std::max(0.0, bmm / dnb - bm * bm) + 1e-6);
  d[static_cast<int>(Descriptor::coarse_contrast)] = sd;
  for (std::size_t k = 0; k < nb; ++k) p.block_dm[k] = (p.block_dm[k] - bm) / (dnb * sd) * p.block_inv[k];
}

}  // namespace detail

std::string_view descriptor_name(Descriptor d) {
  static constexpr std::array<std::string_view, kDescriptorCount> names = {
      "mean_lightness", "lightness_std", "mean_chroma", "mean_a",    "mean_b",    "edge_density", "coarse_contrast",
      "diagonality",    "hue_red",       "hue_yellow",  "hue_green", "hue_blue",  "hue_purple",
      "horizontality",  "coherence"};
  return names[static_cast<int>(d)];
}

ImageDescriptors compute_descriptors(const Image& image) {
  detail::AnalysisFrame frame;
  std::vector<double> row;
  detail::build_analysis_frame(image, frame, row);
  return compute_descriptors(frame.lab);
}

ImageDescriptors compute_descriptors(const LabImage& lab) {
  detail::DescriptorPass pass;
  detail::descriptors_forward(lab, pass);
  return pass.d;
}

namespace detail {

namespace {

[[gnu::always_inline]] inline void lab_gradient_body(const LabImage& lab, const DescriptorPass& p,
                                                     std::span<const double, kDescriptorCount> dv, std::span<double> dL,
                                                     std::span<double> da, std::span<double> db) {
  const int w = lab.width, h = lab.height;
  const std::size_t n = lab.pixels();
  const double inv_n = 1.0 / static_cast<double>(n);
  const auto at = [&](Descriptor x) { return dv[static_cast<int>(x)]; };
  const double mean_l = p.d[Descriptor::mean_lightness];
  const double c_mean = at(Descriptor::mean_lightness) * inv_n;
  const double c_std = at(Descriptor::lightness_std) * inv_n / p.d[Descriptor::lightness_std];
  const double c_chroma = at(Descriptor::mean_chroma) * inv_n;
  const double c_a = at(Descriptor::mean_a) * inv_n, c_b = at(Descriptor::mean_b) * inv_n;
  for (std::size_t i = 0; i < n; ++i) {
    dL[i] = c_mean + c_std * (lab.L[i] - mean_l);
    da[i] = c_chroma * p.dCa[i] + c_a;
    db[i] = c_chroma * p.dCb[i] + c_b;
  }
  for (int k = 0; k < 5; ++k) {
    const double c = dv[kFirstHue + k] * inv_n;
    if (c == 0.0) continue;
    const double* ha = p.hda.data() + k * n;
    const double* hb = p.hdb.data() + k * n;
    for (std::size_t i = 0; i < n; ++i) {
      da[i] += c * ha[i];
      db[i] += c * hb[i];
    }
  }
  const double w_edge = at(Descriptor::edge_density), w_diag = at(Descriptor::diagonality);
  const double w_horiz = at(Descriptor::horizontality), w_coh = at(Descriptor::coherence);
  if (w_edge != 0.0 || w_diag != 0.0 || w_horiz != 0.0 || w_coh != 0.0) {
    // Transpose of the forward differences gx[i] = L[i + 1] - L[i] (not on
    // the last column) and gy[i] = L[i + w] - L[i] (not on the last row):
    // dL[i] gets d[i - 1] - d[i] from each difference's weight d, which is
    // computed twice rather than carried, so that the loops vectorise.
    const double *ex = p.ex.data(), *qx = p.qx.data(), *hx = p.hx.data(), *cx = p.cx.data();
    const double *ey = p.ey.data(), *qy = p.qy.data(), *hy = p.hy.data(), *cy = p.cy.data();
    const auto dgx = [&](std::size_t i) { return w_edge * ex[i] + w_diag * qx[i] + w_horiz * hx[i] + w_coh * cx[i]; };
    const auto dgy = [&](std::size_t i) { return w_edge * ey[i] + w_diag * qy[i] + w_horiz * hy[i] + w_coh * cy[i]; };
    double* g = dL.data();
    for (int v = 0; v < h && w > 1; ++v) {
      const std::size_t r = static_cast<std::size_t>(v) * w;
      g[r] -= dgx(r);
      for (std::size_t i = r + 1; i + 1 < r + w; ++i) g[i] += dgx(i - 1) - dgx(i);
      g[r + w - 1] += dgx(r + w - 2);
    }
    if (h > 1) {
      const std::size_t W = static_cast<std::size_t>(w), last = static_cast<std::size_t>(h - 1) * W;
      for (std::size_t i = 0; i < W; ++i) g[i] -= dgy(i);
      for (std::size_t i = W; i < last; ++i) g[i] += dgy(i - W) - dgy(i);
      for (std::size_t i = last; i < last + W; ++i) g[i] += dgy(i - W);
    }
  }
  const double w_coarse = at(Descriptor::coarse_contrast);
  if (w_coarse != 0.0) {
    const int bs = block_size(w);
    const int bw = std::max(1, w / bs), bh = std::max(1, h / bs);
    for (int by = 0; by < bh; ++by)
      for (int bx = 0; bx < bw; ++bx) {
        const double dm = w_coarse * p.block_dm[static_cast<std::size_t>(by) * bw + bx];
        for (int v = by * bs; v < std::min(h, (by + 1) * bs); ++v)
          for (int u = bx * bs; u < std::min(w, (bx + 1) * bs); ++u) dL[static_cast<std::size_t>(v) * w + u] += dm;
      }
  }
}

void lab_gradient_plain(const LabImage& lab, const DescriptorPass& p, std::span<const double, kDescriptorCount> dv,
                        std::span<double> dL, std::span<double> da, std::span<double> db) {
  lab_gradient_body(lab, p, dv, dL, da, db);
}

[[gnu::target("avx2")]] void lab_gradient_avx2(const LabImage& lab, const DescriptorPass& p,
                                               std::span<const double, kDescriptorCount> dv, std::span<double> dL,
                                               std::span<double> da, std::span<double> db) {
  lab_gradient_body(lab, p, dv, dL, da, db);
}

}  // namespace

// Compiled twice, plain and AVX2 (the same operations either way).
void descriptors_lab_gradient(const LabImage& lab, const DescriptorPass& p, std::span<const double, kDescriptorCount> dv,
                              std::span<double> dL, std::span<double> da, std::span<double> db) {
  cpu_has_avx2() ? lab_gradient_avx2(lab, p, dv, dL, da, db) : lab_gradient_plain(lab, p, dv, dL, da, db);
}

}  // namespace detail

void descriptors_backward(const LabImage& lab, std::span<const double, kDescriptorCount> dv, double scale,
                          std::span<double> grad_rgb) {
  detail::DescriptorPass pass;
  detail::descriptors_forward(lab, pass);
  detail::LabMaps maps;
  maps.sized(lab.pixels());
  detail::descriptors_lab_gradient(lab, pass, dv, maps.L, maps.a, maps.b);
  lab_backward(lab, maps.L, maps.a, maps.b, scale, grad_rgb);
}

}  // namespace sfrida::planner
