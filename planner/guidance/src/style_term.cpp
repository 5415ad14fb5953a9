#include "sfrida/guidance/style_term.hpp"

#include <cmath>

#include <Eigen/Core>

#include "guidance_buffers.hpp"
#include "sfrida/core/cpu_features.hpp"
#include "sfrida/core/lane_sum.hpp"

namespace sfrida::planner {
namespace {

constexpr double kRectEps = 1e-3;
constexpr double kGramEps = 1e-12;
constexpr int kFilters = detail::kStyleFilters;

// The bank on one scale (detail::StyleScale): blur (sigma 1) then d/dx,
// d/dy, d2/dx2, d2/dy2, d2/dxdy (central differences, zero on the border);
// first derivatives x2 so both orders have similar magnitudes at a step
// edge. Then the smooth half-wave rectifiers pos(r) = (r + q) / 2 and
// neg(r) = (q - r) / 2 with q = sqrt(r^2 + eps^2): 10 channels. The maps
// are kept in the caller's workspace: fresh allocations of them (page
// faults) cost more than the arithmetic.
using Scale = detail::StyleScale;

[[gnu::always_inline]] inline void responses_body(Scale& s, detail::BlurBuffers& blur) {
  const int w = s.w, h = s.h;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  s.blurred.resize(n);
  detail::blur_sigma1(s.y, s.blurred, w, h, false, blur);
  for (auto& m : s.r) m.assign(n, 0.0);
  const double* b = s.blurred.data();
  // d/dx first (d2/dxdy is d/dy of it).
  for (int v = 0; v < h; ++v)
    for (int u = 1; u + 1 < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      s.r[0][i] = 0.5 * (b[i + 1] - b[i - 1]);
      s.r[2][i] = b[i + 1] - 2.0 * b[i] + b[i - 1];
    }
  for (int v = 1; v + 1 < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      s.r[1][i] = 0.5 * (b[i + w] - b[i - w]);
      s.r[3][i] = b[i + w] - 2.0 * b[i] + b[i - w];
      s.r[4][i] = 0.5 * (s.r[0][i + w] - s.r[0][i - w]);
    }
  for (int f = 0; f < 2; ++f)
    for (double& v : s.r[f]) v *= 2.0;
  s.F.resize(static_cast<Eigen::Index>(n), kStyleChannels);
  s.slope.resize(static_cast<Eigen::Index>(n), kFilters);
  for (int k = 0; k < kFilters; ++k) {
    const double* __restrict r = s.r[k].data();
    double* __restrict slope = s.slope.col(k).data();
    double* __restrict pos = s.F.col(2 * k).data();
    double* __restrict neg = s.F.col(2 * k + 1).data();
    for (std::size_t i = 0; i < n; ++i) {
      const double q = std::sqrt(r[i] * r[i] + kRectEps * kRectEps);
      slope[i] = r[i] / q;
      pos[i] = 0.5 * (r[i] + q);
      neg[i] = 0.5 * (q - r[i]);
    }
  }
}

// responses compiled twice, plain and AVX2 (the same operations either way).
void responses_plain(Scale& s, detail::BlurBuffers& blur) { responses_body(s, blur); }
[[gnu::target("avx2")]] void responses_avx2(Scale& s, detail::BlurBuffers& blur) { responses_body(s, blur); }

// s.dr -> s.dy, adding `from_coarser` (may be empty) on the blurred map.
void responses_backward(Scale& s, const std::vector<double>& from_coarser, detail::BlurBuffers& blur) {
  const int w = s.w, h = s.h;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  for (int f = 0; f < 2; ++f)
    for (double& v : s.dr[f]) v *= 2.0;
  // d2/dxdy = d/dy of d/dx: its gradient joins d/dx's first.
  for (int v = 1; v + 1 < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      s.dr[0][i + w] += 0.5 * s.dr[4][i];
      s.dr[0][i - w] -= 0.5 * s.dr[4][i];
    }
  s.dblur.assign(n, 0.0);
  double* g = s.dblur.data();
  for (int v = 0; v < h; ++v)
    for (int u = 1; u + 1 < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const double gx = s.dr[0][i], gxx = s.dr[2][i];
      // The d/dx values on the border columns are not responses (always 0): drop them.
      g[i + 1] += 0.5 * gx + gxx;
      g[i - 1] += -0.5 * gx + gxx;
      g[i] -= 2.0 * gxx;
    }
  for (int v = 1; v + 1 < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const double gy = s.dr[1][i], gyy = s.dr[3][i];
      g[i + w] += 0.5 * gy + gyy;
      g[i - w] += -0.5 * gy + gyy;
      g[i] -= 2.0 * gyy;
    }
  if (!from_coarser.empty())
    for (std::size_t i = 0; i < n; ++i) g[i] += from_coarser[i];
  s.dy.resize(n);
  detail::blur_sigma1(s.dblur, s.dy, w, h, true, blur);
}

// 2x2 box average (odd last row/column dropped) and its adjoint.
void downsample2(const std::vector<double>& x, int w, int h, std::vector<double>& out) {
  const int w2 = w / 2, h2 = h / 2;
  out.resize(static_cast<std::size_t>(w2) * h2);
  for (int v = 0; v < h2; ++v)
    for (int u = 0; u < w2; ++u) {
      const std::size_t i = static_cast<std::size_t>(2 * v) * w + 2 * u;
      out[static_cast<std::size_t>(v) * w2 + u] = 0.25 * (x[i] + x[i + 1] + x[i + w] + x[i + w + 1]);
    }
}

void downsample2_backward(const std::vector<double>& g2, int w, int h, std::vector<double>& out) {
  const int w2 = w / 2, h2 = h / 2;
  out.assign(static_cast<std::size_t>(w) * h, 0.0);
  for (int v = 0; v < h2; ++v)
    for (int u = 0; u < w2; ++u) {
      const double d = 0.25 * g2[static_cast<std::size_t>(v) * w2 + u];
      const std::size_t i = static_cast<std::size_t>(2 * v) * w + 2 * u;
      out[i] += d;
      out[i + 1] += d;
      out[i + w] += d;
      out[i + w + 1] += d;
    }
}

using Features = detail::StyleScale::Features;
using Square = std::array<double, kStyleChannels * kStyleChannels>;  // row-major

// G = F^T F / n, the Gram matrix of the channels (symmetric: the upper
// half computed, mirrored), and dF = F M for a square M: column by column
// over the pixels, so that the loops vectorise; compiled plain and AVX2,
// the same operations either way.
[[gnu::always_inline]] inline void gram_body(const Features& F, Square& G) {
  const auto n = static_cast<std::size_t>(F.rows());
  for (int a = 0; a < kStyleChannels; ++a)
    for (int b = a; b < kStyleChannels; ++b) {
      const double g = lane_dot({F.col(a).data(), n}, {F.col(b).data(), n}) / static_cast<double>(n);
      G[a * kStyleChannels + b] = G[b * kStyleChannels + a] = g;
    }
}

/// Rows of a block of times_matrix: their sums stay in registers while the
/// channels are added in.
constexpr Eigen::Index kRowBlock = 16;

template <Eigen::Index B>
[[gnu::always_inline]] inline void times_matrix_block(const Features& F, const Square& M, Features& out,
                                                      Eigen::Index i0, int c) {
  double acc[B];
  const double* f0 = F.col(0).data() + i0;
  for (Eigen::Index b = 0; b < B; ++b) acc[b] = f0[b] * M[c];
  for (int a = 1; a < kStyleChannels; ++a) {
    const double* f = F.col(a).data() + i0;
    const double m = M[a * kStyleChannels + c];
    for (Eigen::Index b = 0; b < B; ++b) acc[b] += f[b] * m;
  }
  double* dst = out.col(c).data() + i0;
  for (Eigen::Index b = 0; b < B; ++b) dst[b] = acc[b];
}

[[gnu::always_inline]] inline void times_matrix_body(const Features& F, const Square& M, Features& out) {
  const Eigen::Index n = F.rows();
  for (int c = 0; c < kStyleChannels; ++c) {
    Eigen::Index i = 0;
    for (; i + kRowBlock <= n; i += kRowBlock) times_matrix_block<kRowBlock>(F, M, out, i, c);
    for (; i < n; ++i) times_matrix_block<1>(F, M, out, i, c);
  }
}

void gram_plain(const Features& F, Square& G) { gram_body(F, G); }
[[gnu::target("avx2")]] void gram_avx2(const Features& F, Square& G) { gram_body(F, G); }
void times_matrix_plain(const Features& F, const Square& M, Features& out) { times_matrix_body(F, M, out); }
[[gnu::target("avx2")]] void times_matrix_avx2(const Features& F, const Square& M, Features& out) {
  times_matrix_body(F, M, out);
}

void gram(const Features& F, Square& G) { cpu_has_avx2() ? gram_avx2(F, G) : gram_plain(F, G); }
void times_matrix(const Features& F, const Square& M, Features& out) {
  cpu_has_avx2() ? times_matrix_avx2(F, M, out) : times_matrix_plain(F, M, out);
}

detail::StylePass& forward(const Image& image, detail::GuidanceBuffers& buffers) {
  detail::StylePass& p = buffers.style;
  // Texture and color statistics are global: read on the analysis frame.
  const LabImage& lab = detail::analysis_frame(image, buffers).lab;
  int w = lab.width, h = lab.height;
  for (int s = 0; s < kStyleScales; ++s) {
    Scale& sc = p.scales[s];
    if (s == 0) {
      sc.y.resize(lab.L.size());
      for (std::size_t i = 0; i < sc.y.size(); ++i) sc.y[i] = lab.L[i] / 100.0;
    } else {
      // The blurred map of the finer scale, so the pyramid does not alias.
      downsample2(p.scales[s - 1].blurred, w, h, sc.y);
      w /= 2;
      h /= 2;
    }
    sc.w = w;
    sc.h = h;
    cpu_has_avx2() ? responses_avx2(sc, buffers.blur) : responses_plain(sc, buffers.blur);
    gram(sc.F, p.stats.gram[s]);
  }
  const std::size_t n = lab.pixels();
  std::array<const std::vector<double>*, 3> ch = {&lab.L, &lab.a, &lab.b};
  for (int c = 0; c < 3; ++c) {
    // The statistics of v = x / 100: sum x / 100 and sum x^2 / 100^2.
    const double s = lane_sum(*ch[c]) / 100.0, ss = lane_sum_of_squares(*ch[c]) / (100.0 * 100.0);
    const double m = s / n;
    p.stats.color[c] = m;
    p.stats.color[3 + c] = std::sqrt(std::max(0.0, ss / n - m * m) + 1e-8);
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

StyleStatistics style_statistics(const Image& image) {
  GuidanceWorkspace workspace;
  return forward(image, workspace.buffers()).stats;
}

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

double color_distance(const StyleStatistics& a, const StyleStatistics& b) {
  double d = 0.0;
  for (int k = 0; k < 6; ++k) d += (a.color[k] - b.color[k]) * (a.color[k] - b.color[k]);
  return d;
}

StyleTerm::StyleTerm(const Image& style) : target_(style_statistics(style)) {}

std::unique_ptr<TermWorkspace> StyleTerm::make_workspace() const { return std::make_unique<GuidanceWorkspace>(); }

double StyleTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image,
                             TermWorkspace* workspace) const {
  detail::GuidanceBuffers& buffers = workspace_as<GuidanceWorkspace>(workspace, "style").buffers();
  detail::StylePass& p = forward(painting, buffers);
  const double loss = texture_distance(p.stats, target_) + color_distance(p.stats, target_);
  if (scale == 0.0) return loss;
  // Texture: back through the Gram matrices, rectifiers, filters and pyramid.
  const double inv = 1.0 / gram_norm2(target_);
  std::vector<double>& from_coarser = p.from_coarser;
  from_coarser.clear();
  for (int s = kStyleScales - 1; s >= 0; --s) {
    Scale& sc = p.scales[s];
    const auto& G = p.stats.gram[s];
    // d/dG of |G - T|^2 / |T|^2 (symmetric), then dF = 2 F dG / n (G = F^T F / n).
    std::array<double, kStyleChannels * kStyleChannels> dG;
    for (int k = 0; k < kStyleChannels * kStyleChannels; ++k) dG[k] = 2.0 * (G[k] - target_.gram[s][k]) * inv;
    const Eigen::Index n = sc.F.rows();
    sc.dF.resize(n, kStyleChannels);
    times_matrix(sc.F, dG, sc.dF);
    const double k2n = 2.0 / static_cast<double>(n);
    for (int k = 0; k < kFilters; ++k) {
      sc.dr[k].resize(static_cast<std::size_t>(n));
      double* __restrict dr = sc.dr[k].data();
      const double* __restrict rq = sc.slope.col(k).data();
      const double* __restrict dpos = sc.dF.col(2 * k).data();
      const double* __restrict dneg = sc.dF.col(2 * k + 1).data();
      for (Eigen::Index i = 0; i < n; ++i)
        dr[i] = k2n * (dpos[i] * 0.5 * (1.0 + rq[i]) - dneg[i] * 0.5 * (1.0 - rq[i]));
    }
    responses_backward(sc, from_coarser, buffers.blur);
    if (s > 0) downsample2_backward(sc.dy, p.scales[s - 1].w, p.scales[s - 1].h, from_coarser);
  }
  // Color statistics.
  const LabImage& lab = buffers.frame.lab;
  const std::size_t n = lab.pixels();
  std::array<const std::vector<double>*, 3> ch = {&lab.L, &lab.a, &lab.b};
  detail::LabMaps& grad = buffers.lab_grad;
  grad.sized(n);  // written in full below
  std::array<std::vector<double>*, 3> dlab = {&grad.L, &grad.a, &grad.b};
  for (int c = 0; c < 3; ++c) {
    const double m = p.stats.color[c], sd = p.stats.color[3 + c];
    const double gm = 2.0 * (m - target_.color[c]);
    const double gs = 2.0 * (sd - target_.color[3 + c]);
    // (gm / n + gs (x / 100 - m) / (n sd)) / 100, its constants taken out.
    const double k0 = gm / n / 100.0, k1 = gs / (n * sd) / 100.0;
    const double* __restrict x = ch[c]->data();
    double* __restrict out = dlab[c]->data();
    for (std::size_t i = 0; i < n; ++i) out[i] = k0 + k1 * (x[i] / 100.0 - m);
  }
  const std::vector<double>& dy0 = p.scales[0].dy;
  for (std::size_t i = 0; i < n; ++i) (*dlab[0])[i] += dy0[i] / 100.0;
  detail::spread_frame_gradient(buffers, grad.L, grad.a, grad.b, scale, grad_image);
  return loss;
}

}  // namespace sfrida::planner
