#include "guidance_frame.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <immintrin.h>

#include "sfrida/core/cielab_constants.hpp"
#include "sfrida/core/cpu_features.hpp"

namespace sfrida::planner::detail {
namespace {

constexpr auto& kM = cielab::kSrgbToXyz;
constexpr auto& kWhite = cielab::kD65White;
constexpr double kDelta = cielab::kDelta;
// kM[r][c] / kWhite[r].
constexpr double kMw[3][3] = {{kM[0][0] / kWhite[0], kM[0][1] / kWhite[0], kM[0][2] / kWhite[0]},
                              {kM[1][0] / kWhite[1], kM[1][1] / kWhite[1], kM[1][2] / kWhite[1]},
                              {kM[2][0] / kWhite[2], kM[2][1] / kWhite[2], kM[2][2] / kWhite[2]}};

// The curved parts only: the linear segments below the sRGB and CIELAB
// break points are exact, and the tables start at the break points, where
// the slope of the sRGB decoding jumps slightly (built once at start-up: no
// guard on the hot path).
constexpr double kSrgbBreak = 0.04045;
constexpr double kLabBreak = kDelta * kDelta * kDelta;
const CubicTable<1024> kDecode(kSrgbBreak, 1.0, [](double c, double& lin, double& d) {
  lin = std::pow((c + 0.055) / 1.055, 2.4);
  d = 2.4 / 1.055 * std::pow((c + 0.055) / 1.055, 1.4);
});
// CIELAB f(t) (t = X/Xn etc. is at most 1 for sRGB in [0, 1]).
const CubicTable<2048> kF(kLabBreak, 1.0625, [](double x, double& f, double& d) {
  f = std::cbrt(x);
  d = 1.0 / (3.0 * f * f);
});

// Branch-free, in the order of operations of the AVX2 form below (four
// pixels at a time, the tables read with gathers): each selection picks
// what a branch would, with the table read at a point clamped into its range.
[[gnu::always_inline]] inline void decode(double c, double& lin, double& d) {
  // the clamp of lab_image.cpp: zero slope outside [0, 1]
  double tv = 0.0, td = 0.0;
  kDecode.eval(std::min(1.0, std::max(kSrgbBreak, c)), tv, td);
  const bool outside = (c <= 0.0) | (c >= 1.0), linear = c <= kSrgbBreak;
  lin = outside ? (c <= 0.0 ? 0.0 : 1.0) : (linear ? c / 12.92 : tv);
  d = outside ? 0.0 : (linear ? 1.0 / 12.92 : td);
}

[[gnu::always_inline]] inline void lab_f(double t, double& f, double& d) {
  double tv = 0.0, td = 0.0;
  kF.eval(std::min(1.0625, std::max(kLabBreak, t)), tv, td);
  const bool linear = t <= kLabBreak;
  f = linear ? t / (3.0 * kDelta * kDelta) + 4.0 / 29.0 : tv;
  d = linear ? 1.0 / (3.0 * kDelta * kDelta) : td;
}

/// table_lab_row in plain form: n pixels given as planes R, G, B; 9 Jacobian entries per pixel.
[[gnu::always_inline]] inline void table_lab_body(const double* __restrict R, const double* __restrict G,
                                                  const double* __restrict B, int n, double* __restrict L,
                                                  double* __restrict A, double* __restrict Bs,
                                                  std::array<double, 9>* __restrict J) {
  for (int u = 0; u < n; ++u) {
    const double rgb[3] = {R[u], G[u], B[u]};
    double lin[3], dlin[3];
    for (int c = 0; c < 3; ++c) decode(rgb[c], lin[c], dlin[c]);
    double f[3], df[3];
    for (int r = 0; r < 3; ++r) {
      const double t = kMw[r][0] * lin[0] + kMw[r][1] * lin[1] + kMw[r][2] * lin[2];
      lab_f(t, f[r], df[r]);
    }
    L[u] = 116.0 * f[1] - 16.0;
    A[u] = 500.0 * (f[0] - f[1]);
    Bs[u] = 200.0 * (f[1] - f[2]);
    std::array<double, 9>& Ju = J[u];
    for (int c = 0; c < 3; ++c) {
      const double d0 = df[0] * kMw[0][c] * dlin[c], d1 = df[1] * kMw[1][c] * dlin[c], d2 = df[2] * kMw[2][c] * dlin[c];
      Ju[c] = 116.0 * d1;
      Ju[3 + c] = 500.0 * (d0 - d1);
      Ju[6 + c] = 200.0 * (d1 - d2);
    }
  }
}

void table_lab_plain(const double* R, const double* G, const double* B, int n, double* L, double* A, double* Bs,
                     std::array<double, 9>* J) {
  table_lab_body(R, G, B, n, L, A, Bs, J);
}

// The AVX2 form, four pixels at a time, with the operations of
// table_lab_body in the same order (no FMA; the selections as compares and
// blends; the tables read with gathers), so the bits are the same; the
// last n % 4 pixels by table_lab_body.

/// std::max(a, b) and std::min(a, b) on four lanes: a < b ? b : a, b < a ? b : a.
[[gnu::target("avx2")]] inline __m256d max_std(__m256d a, __m256d b) {
  return _mm256_blendv_pd(a, b, _mm256_cmp_pd(a, b, _CMP_LT_OQ));
}
[[gnu::target("avx2")]] inline __m256d min_std(__m256d a, __m256d b) {
  return _mm256_blendv_pd(a, b, _mm256_cmp_pd(b, a, _CMP_LT_OQ));
}

/// CubicTable::eval on four lanes.
template <int N>
[[gnu::target("avx2")]] inline void eval_avx2(const CubicTable<N>& T, __m256d x, __m256d& v, __m256d& dv) {
  const __m256d inv_step = _mm256_set1_pd(T.inv_step);
  const __m256d s = _mm256_mul_pd(_mm256_sub_pd(x, _mm256_set1_pd(T.lo)), inv_step);
  const __m128i i = _mm_min_epi32(_mm256_cvttpd_epi32(s), _mm_set1_epi32(N - 1));
  const __m256d t = _mm256_sub_pd(s, _mm256_cvtepi32_pd(i));
  const __m128i at = _mm_slli_epi32(i, 2);  // four coefficients per interval
  const double* c = T.c[0].data();
  const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  const __m256d k0 = _mm256_mask_i32gather_pd(_mm256_setzero_pd(), c, at, all, 8);
  const __m256d k1 = _mm256_mask_i32gather_pd(_mm256_setzero_pd(), c + 1, at, all, 8);
  const __m256d k2 = _mm256_mask_i32gather_pd(_mm256_setzero_pd(), c + 2, at, all, 8);
  const __m256d k3 = _mm256_mask_i32gather_pd(_mm256_setzero_pd(), c + 3, at, all, 8);
  v = _mm256_add_pd(_mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(k3, t), k2), t), k1), t), k0);
  const __m256d a = _mm256_add_pd(_mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(3.0), k3), t),
                                  _mm256_mul_pd(_mm256_set1_pd(2.0), k2));
  dv = _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(a, t), k1), inv_step);
}

[[gnu::target("avx2")]] inline void decode_avx2(__m256d c, __m256d& lin, __m256d& d) {
  __m256d tv, td;
  eval_avx2(kDecode, min_std(_mm256_set1_pd(1.0), max_std(_mm256_set1_pd(kSrgbBreak), c)), tv, td);
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  const __m256d at_or_below_0 = _mm256_cmp_pd(c, zero, _CMP_LE_OQ);
  const __m256d outside = _mm256_or_pd(at_or_below_0, _mm256_cmp_pd(c, one, _CMP_GE_OQ));
  const __m256d linear = _mm256_cmp_pd(c, _mm256_set1_pd(kSrgbBreak), _CMP_LE_OQ);
  const __m256d inside = _mm256_blendv_pd(tv, _mm256_div_pd(c, _mm256_set1_pd(12.92)), linear);
  lin = _mm256_blendv_pd(inside, _mm256_blendv_pd(one, zero, at_or_below_0), outside);
  d = _mm256_blendv_pd(_mm256_blendv_pd(td, _mm256_set1_pd(1.0 / 12.92), linear), zero, outside);
}

[[gnu::target("avx2")]] inline void lab_f_avx2(__m256d t, __m256d& f, __m256d& d) {
  __m256d tv, td;
  eval_avx2(kF, min_std(_mm256_set1_pd(1.0625), max_std(_mm256_set1_pd(kLabBreak), t)), tv, td);
  const __m256d linear = _mm256_cmp_pd(t, _mm256_set1_pd(kLabBreak), _CMP_LE_OQ);
  const __m256d lf = _mm256_add_pd(_mm256_div_pd(t, _mm256_set1_pd(3.0 * kDelta * kDelta)), _mm256_set1_pd(4.0 / 29.0));
  f = _mm256_blendv_pd(tv, lf, linear);
  d = _mm256_blendv_pd(td, _mm256_set1_pd(1.0 / (3.0 * kDelta * kDelta)), linear);
}

/// k x on four lanes.
[[gnu::target("avx2")]] inline __m256d mul(double k, __m256d x) { return _mm256_mul_pd(_mm256_set1_pd(k), x); }

[[gnu::target("avx2")]] void table_lab_avx2(const double* R, const double* G, const double* B, int n, double* L,
                                            double* A, double* Bs, std::array<double, 9>* J) {
  int u = 0;
  for (; u + 4 <= n; u += 4) {
    const __m256d rgb[3] = {_mm256_loadu_pd(R + u), _mm256_loadu_pd(G + u), _mm256_loadu_pd(B + u)};
    __m256d lin[3], dlin[3];
    for (int c = 0; c < 3; ++c) decode_avx2(rgb[c], lin[c], dlin[c]);
    __m256d f[3], df[3];
    for (int r = 0; r < 3; ++r) {
      const __m256d t =
          _mm256_add_pd(_mm256_add_pd(mul(kMw[r][0], lin[0]), mul(kMw[r][1], lin[1])), mul(kMw[r][2], lin[2]));
      lab_f_avx2(t, f[r], df[r]);
    }
    _mm256_storeu_pd(L + u, _mm256_sub_pd(mul(116.0, f[1]), _mm256_set1_pd(16.0)));
    _mm256_storeu_pd(A + u, mul(500.0, _mm256_sub_pd(f[0], f[1])));
    _mm256_storeu_pd(Bs + u, mul(200.0, _mm256_sub_pd(f[1], f[2])));
    alignas(32) double jac[9][4];
    for (int c = 0; c < 3; ++c) {
      // df[r] * kMw[r][c] * dlin[c], left to right as in table_lab_body
      const __m256d d0 = _mm256_mul_pd(_mm256_mul_pd(df[0], _mm256_set1_pd(kMw[0][c])), dlin[c]);
      const __m256d d1 = _mm256_mul_pd(_mm256_mul_pd(df[1], _mm256_set1_pd(kMw[1][c])), dlin[c]);
      const __m256d d2 = _mm256_mul_pd(_mm256_mul_pd(df[2], _mm256_set1_pd(kMw[2][c])), dlin[c]);
      _mm256_store_pd(jac[c], mul(116.0, d1));
      _mm256_store_pd(jac[3 + c], mul(500.0, _mm256_sub_pd(d0, d1)));
      _mm256_store_pd(jac[6 + c], mul(200.0, _mm256_sub_pd(d1, d2)));
    }
    for (int l = 0; l < 4; ++l)
      for (int k = 0; k < 9; ++k) J[u + l][static_cast<std::size_t>(k)] = jac[k][l];
  }
  table_lab_body(R + u, G + u, B + u, n - u, L + u, A + u, Bs + u, J + u);
}

}  // namespace

void table_lab_row(const double* R, const double* G, const double* B, int n, double* L, double* A, double* Bs,
                   std::array<double, 9>* J, bool simd) {
  if (simd && cpu_has_avx2())
    table_lab_avx2(R, G, B, n, L, A, Bs, J);
  else
    table_lab_plain(R, G, B, n, L, A, Bs, J);
}

int analysis_factor(int width) { return std::max(1, width / kAnalysisWidth); }

void build_analysis_frame(const Image& image, AnalysisFrame& fr, std::vector<double>& row) {
  const int W = image.width, H = image.height, f = analysis_factor(W);
  const int w = (W + f - 1) / f, h = (H + f - 1) / f;
  fr.full_width = W;
  fr.full_height = H;
  fr.factor = f;
  LabImage& lab = fr.lab;
  lab.width = w;
  lab.height = h;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  lab.L.resize(n);
  lab.a.resize(n);
  lab.b.resize(n);
  lab.jacobian.resize(n);
  fr.inv_count.resize(n);
  row.resize(6 * static_cast<std::size_t>(w));  // the box sums, then the means as three planes
  const std::span<double> planes(row.data() + 3 * static_cast<std::size_t>(w), 3 * static_cast<std::size_t>(w));
  for (int v = 0; v < h; ++v) {
    const int v0 = v * f, v1 = std::min(H, v0 + f);
    if (f == 1) {
      std::copy_n(image.rgb.data() + 3 * static_cast<std::size_t>(v) * W, 3 * W, row.data());
    } else {
      // Box sums of f x f pixels (partial boxes at the right and bottom edges).
      std::fill_n(row.begin(), 3 * w, 0.0);
      for (int y = v0; y < v1; ++y) {
        const double* src = image.rgb.data() + 3 * static_cast<std::size_t>(y) * W;
        for (int u = 0; u < w; ++u) {
          double* dst = row.data() + 3 * u;
          const int x1 = std::min(W, (u + 1) * f);
          for (int x = u * f; x < x1; ++x) {
            dst[0] += src[3 * x];
            dst[1] += src[3 * x + 1];
            dst[2] += src[3 * x + 2];
          }
        }
      }
    }
    // The box means as planes, then the row through the tables at once.
    double *R = planes.data(), *G = R + w, *B = G + w;
    for (int u = 0; u < w; ++u) {
      const int cw = std::min(W, (u + 1) * f) - u * f;
      const double inv = 1.0 / (static_cast<double>(cw) * (v1 - v0));
      fr.inv_count[static_cast<std::size_t>(v) * w + u] = inv;
      R[u] = row[3 * u] * inv;
      G[u] = row[3 * u + 1] * inv;
      B[u] = row[3 * u + 2] * inv;
    }
    const std::size_t i0 = static_cast<std::size_t>(v) * w;
    table_lab_row(R, G, B, w, lab.L.data() + i0, lab.a.data() + i0, lab.b.data() + i0, lab.jacobian.data() + i0);
  }
}

namespace {

[[gnu::always_inline]] inline void frame_backward_body(const AnalysisFrame& fr, std::span<const double> dL,
                                                       std::span<const double> da, std::span<const double> db,
                                                       double scale, std::span<double> grad_rgb,
                                                       std::vector<double>& g) {
  const LabImage& lab = fr.lab;
  const int w = lab.width, h = lab.height, f = fr.factor, W = fr.full_width, H = fr.full_height;
  g.resize(3 * static_cast<std::size_t>(w));
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const double gl = dL.empty() ? 0.0 : dL[i];
      const double ga = da.empty() ? 0.0 : da[i];
      const double gb = db.empty() ? 0.0 : db[i];
      const auto& J = lab.jacobian[i];
      const double s = scale * fr.inv_count[i];
      for (int c = 0; c < 3; ++c) g[3 * u + c] = s * (J[c] * gl + J[3 + c] * ga + J[6 + c] * gb);
    }
    const int v0 = v * f, v1 = std::min(H, v0 + f);
    for (int y = v0; y < v1; ++y) {
      double* dst = grad_rgb.data() + 3 * static_cast<std::size_t>(y) * W;
      if (f == 1) {
        for (int k = 0; k < 3 * W; ++k) dst[k] += g[k];
      } else if (f == 2) {
        const int pairs = W / 2;
        for (int u = 0; u < pairs; ++u) {
          const double* src = g.data() + 3 * u;
          double* d = dst + 6 * u;
          d[0] += src[0];
          d[1] += src[1];
          d[2] += src[2];
          d[3] += src[0];
          d[4] += src[1];
          d[5] += src[2];
        }
        if (W % 2)
          for (int c = 0; c < 3; ++c) dst[3 * (W - 1) + c] += g[3 * (w - 1) + c];
      } else {
        for (int x = 0; x < W; ++x) {
          const double* src = g.data() + 3 * (x / f);
          dst[3 * x] += src[0];
          dst[3 * x + 1] += src[1];
          dst[3 * x + 2] += src[2];
        }
      }
    }
  }
}

void frame_backward_plain(const AnalysisFrame& fr, std::span<const double> dL, std::span<const double> da,
                          std::span<const double> db, double scale, std::span<double> grad_rgb, std::vector<double>& g) {
  frame_backward_body(fr, dL, da, db, scale, grad_rgb, g);
}

[[gnu::target("avx2")]] void frame_backward_avx2(const AnalysisFrame& fr, std::span<const double> dL,
                                                 std::span<const double> da, std::span<const double> db, double scale,
                                                 std::span<double> grad_rgb, std::vector<double>& g) {
  frame_backward_body(fr, dL, da, db, scale, grad_rgb, g);
}

}  // namespace

// Compiled twice, plain and AVX2 (the same operations either way).
void frame_backward(const AnalysisFrame& fr, std::span<const double> dL, std::span<const double> da,
                    std::span<const double> db, double scale, std::span<double> grad_rgb, std::vector<double>& g) {
  cpu_has_avx2() ? frame_backward_avx2(fr, dL, da, db, scale, grad_rgb, g)
                 : frame_backward_plain(fr, dL, da, db, scale, grad_rgb, g);
}

}  // namespace sfrida::planner::detail

namespace sfrida::planner::detail {
namespace {

constexpr int kBlurR = 3;  // conv_rows_body writes out its seven taps

const std::array<double, 2 * kBlurR + 1>& blur_kernel() {
  static const auto k = [] {
    std::array<double, 2 * kBlurR + 1> t{};
    double s = 0.0;
    for (int i = -kBlurR; i <= kBlurR; ++i) s += (t[static_cast<std::size_t>(i + kBlurR)] = std::exp(-0.5 * i * i));
    for (double& v : t) v /= s;
    return t;
  }();
  return k;
}

// 1 / (sum of the kernel taps inside [0, n)) for each position.
void inv_norm(int n, std::vector<double>& out) {
  const auto& k = blur_kernel();
  out.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    for (int j = -kBlurR; j <= kBlurR; ++j)
      if (i + j >= 0 && i + j < n) s += k[static_cast<std::size_t>(j + kBlurR)];
    out[static_cast<std::size_t>(i)] = 1.0 / s;
  }
}

// out = K_rows(x), zero padded, optionally times inv_nx per column. The
// columns whose taps all lie inside run without a test, so that they
// vectorise; the three at each end count only their inside taps.
[[gnu::always_inline]] inline void conv_rows_body(const double* x, double* out, int w, int h, const double* mul_col) {
  static_assert(kBlurR == 3, "the seven taps below");
  const auto& k = blur_kernel();
  const double k0 = k[0], k1 = k[1], k2 = k[2], k3 = k[3], k4 = k[4], k5 = k[5], k6 = k[6];
  const auto border = [&](const double* src, int u) {
    double s = 0.0;
    for (int j = -kBlurR; j <= kBlurR; ++j)
      if (u + j >= 0 && u + j < w) s += k[static_cast<std::size_t>(j + kBlurR)] * src[u + j];
    return s;
  };
  for (int v = 0; v < h; ++v) {
    const double* __restrict src = x + static_cast<std::size_t>(v) * w;
    double* __restrict dst = out + static_cast<std::size_t>(v) * w;
    const int lo = std::min(kBlurR, w), hi = std::max(lo, w - kBlurR);
    for (int u = 0; u < lo; ++u) dst[u] = border(src, u);
    for (int u = lo; u < hi; ++u)
      dst[u] = k0 * src[u - 3] + k1 * src[u - 2] + k2 * src[u - 1] + k3 * src[u] + k4 * src[u + 1] + k5 * src[u + 2] +
               k6 * src[u + 3];
    for (int u = hi; u < w; ++u) dst[u] = border(src, u);
    if (mul_col)
      for (int u = 0; u < w; ++u) dst[u] *= mul_col[u];
  }
}

// out = K_cols(x), zero padded, optionally times inv_ny per row.
[[gnu::always_inline]] inline void conv_cols_body(const double* x, double* out, int w, int h, const double* mul_row) {
  const auto& k = blur_kernel();
  for (int v = 0; v < h; ++v) {
    double* __restrict dst = out + static_cast<std::size_t>(v) * w;
    std::fill(dst, dst + w, 0.0);
    for (int j = -kBlurR; j <= kBlurR; ++j) {
      if (v + j < 0 || v + j >= h) continue;
      const double kj = k[static_cast<std::size_t>(j + kBlurR)];
      const double* __restrict src = x + static_cast<std::size_t>(v + j) * w;
      for (int u = 0; u < w; ++u) dst[u] += kj * src[u];
    }
    if (mul_row)
      for (int u = 0; u < w; ++u) dst[u] *= mul_row[v];
  }
}

void conv_rows_plain(const double* x, double* out, int w, int h, const double* mul) { conv_rows_body(x, out, w, h, mul); }
[[gnu::target("avx2")]] void conv_rows_avx2(const double* x, double* out, int w, int h, const double* mul) {
  conv_rows_body(x, out, w, h, mul);
}
void conv_cols_plain(const double* x, double* out, int w, int h, const double* mul) { conv_cols_body(x, out, w, h, mul); }
[[gnu::target("avx2")]] void conv_cols_avx2(const double* x, double* out, int w, int h, const double* mul) {
  conv_cols_body(x, out, w, h, mul);
}

void conv_rows(const double* x, double* out, int w, int h, const double* mul_col) {
  cpu_has_avx2() ? conv_rows_avx2(x, out, w, h, mul_col) : conv_rows_plain(x, out, w, h, mul_col);
}
void conv_cols(const double* x, double* out, int w, int h, const double* mul_row) {
  cpu_has_avx2() ? conv_cols_avx2(x, out, w, h, mul_row) : conv_cols_plain(x, out, w, h, mul_row);
}

}  // namespace

void blur_sigma1(std::span<const double> x, std::span<double> out, int w, int h, bool transpose, BlurBuffers& buffers) {
  std::vector<double>&tmp = buffers.tmp, &nx = buffers.inv_norm_x, &ny = buffers.inv_norm_y, &scaled = buffers.scaled;
  if (buffers.norm_width != w) inv_norm(buffers.norm_width = w, nx);
  if (buffers.norm_height != h) inv_norm(buffers.norm_height = h, ny);
  const std::size_t n = static_cast<std::size_t>(w) * h;
  tmp.resize(n);
  if (!transpose) {
    // (K x) / (nx ny): rows, divide by nx; columns, divide by ny.
    conv_rows(x.data(), tmp.data(), w, h, nx.data());
    conv_cols(tmp.data(), out.data(), w, h, ny.data());
  } else {
    // Adjoint: divide by ny, columns; divide by nx, rows (K is symmetric).
    scaled.resize(n);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        scaled[i] = x[i] * ny[static_cast<std::size_t>(v)];
      }
    conv_cols(scaled.data(), tmp.data(), w, h, nullptr);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) tmp[static_cast<std::size_t>(v) * w + u] *= nx[static_cast<std::size_t>(u)];
    conv_rows(tmp.data(), out.data(), w, h, nullptr);
  }
}

}  // namespace sfrida::planner::detail
