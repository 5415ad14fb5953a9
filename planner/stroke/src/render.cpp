#include "sfrida/stroke/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <immintrin.h>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "render_footprint.hpp"
#include "sfrida/core/cpu_features.hpp"
#include "sfrida/core/exp_reproducible.hpp"
#include "sfrida/core/thread_pool.hpp"

// The stroke model and its backward pass are written out in
// docs/stroke_model.md; the comments below refer to its equations.

namespace sfrida::planner {
namespace {

using detail::Footprint;
using detail::kPoints;
using detail::kSegments;
using detail::ModelConstants;
using detail::V2;

/// Image rows per band. Bands are the unit of parallel work and of summation
/// order; their layout depends only on the image height, never on the thread
/// count, which makes every output independent of it.
constexpr int kBandRows = 16;

/// Largest raster side: a pixel record keeps its column and row in 16 bits
/// (a division per record to recover them from v * W + u cost more).
constexpr int kMaxSide = 65535;

/// One painted pixel of one stroke, as the backward pass needs it.
struct PixelRecord {
  double f;       ///< closest-point parameter on segment k
  double nx, ny;  ///< unit vector from the closest point to the pixel centre (0 on the centreline)
  double frac;    ///< t N - j
  double alpha;
  double dadx;       ///< d(alpha)/dX [1/px]
  double pre[3];     ///< color under the stroke before it was painted
  std::uint16_t u, v;  ///< the pixel (the raster is at most kMaxSide a side)
  std::int16_t k;    ///< segment of the maximum in X
  std::int16_t j;    ///< arc segment; negative (-(j + 1)) where t is clamped to [0, 1]
};
static_assert(sizeof(PixelRecord) == 80, "docs/stroke_model.md gives the tape's bytes per painted pixel");

/// Gradient accumulators of one stroke on the intermediate variables, flat so
/// that zeroing and summing are simple loops.
struct Accum {
  static constexpr int kGp = 0;                     // dL/dP[i] (x, y), 2 * kPoints
  static constexpr int kGr = kGp + 2 * kPoints;     // dL/dr[i]
  static constexpr int kGs = kGr + kPoints;         // dL/dS[j] (cumulative arc length)
  static constexpr int kGl = kGs + kSegments;       // dL/dlen[j], the fractional part
  static constexpr int kGcol = kGl + kSegments;     // dL/dcolor
  static constexpr int kT = kGcol + 3;              // sums for dt/dP: A (x, y), B, C
  static constexpr int kSize = kT + 4;
  std::array<double, kSize> v{};
};

struct Span {
  int stroke;
  std::size_t begin, end;
};

struct Band {
  int v0{}, v1{};  ///< rows [v0, v1)
  std::vector<PixelRecord> records;
  std::vector<Span> spans;
  std::vector<Accum> accum;
  std::vector<double> G;  ///< d(loss)/d(color) for the band's rows while running backward
};

/// Row buffers of one worker: the best X so far at each column, the segment
/// it came from and its closest-point parameter f (the winner's offset and
/// distance are recomputed from those, with the same arithmetic). All double
/// so that the scan over a row vectorises as one lane type.
/// Spare columns after the last: the vector scan's last step may run past b.
constexpr int kScanPad = 3;

struct RowScratch {
  std::vector<double> best, f, k;
  /// What shade_row computes per column for the compositing and the tape.
  std::vector<double> alpha, dadx, frac, nx, ny;
  std::vector<std::int32_t> jcode;  ///< the record's j: arc segment, -(j + 1) where t is clamped
  void ensure(int width) {
    const auto w = static_cast<std::size_t>(width + kScanPad);
    if (best.size() >= w) return;
    best.assign(w, -std::numeric_limits<double>::infinity());
    f.assign(w, 0.0);
    k.assign(w, 0.0);
    for (auto* m : {&alpha, &dadx, &frac, &nx, &ny}) m->assign(w, 0.0);
    jcode.assign(w, 0);
  }
};

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

/// Strokes per task when footprints are built and gradients mapped to the
/// parameters over the pool (a few microseconds each).
constexpr std::size_t kFootprintChunk = 64;

/// f(i) for every stroke i < n, in chunks of kFootprintChunk over the pool;
/// each f(i) is stroke i's alone.
template <class F>
void for_each_stroke(ThreadPool& pool, std::size_t n, F f) {
  const int chunks = static_cast<int>((n + kFootprintChunk - 1) / kFootprintChunk);
  pool.run(chunks, [&](int c, int) {
    const std::size_t i0 = static_cast<std::size_t>(c) * kFootprintChunk;
    for (std::size_t i = i0; i < std::min(n, i0 + kFootprintChunk); ++i) f(i);
  });
}

int band_count(int height) { return (height + kBandRows - 1) / kBandRows; }

/// One segment's closest-point search along a row, columns [a, b]: where its
/// X = r(f) - |w - f D| beats best[u], it takes the column (strict >, so the
/// first segment wins a tie, as segments run in order). `dominated`: one end
/// disc holds the other and f is that end, `f_fixed`.
struct SegmentScan {
  double px, py, dx, dy, inv_d2, inv_len, taper, rk, dr, k;
  bool dominated;
  double f_fixed;
};

void scan_scalar(const SegmentScan& s, double wy, int a, int b, double* best, double* fb, double* kb) {
  for (int u = a; u <= b; ++u) {
    const double wx = (u + 0.5) - s.px;
    double f = s.f_fixed;
    if (!s.dominated) {
      // Maximiser of r(f) - |w - f D| over f in [0, 1] (tapered capsule).
      const double f0 = (wx * s.dx + wy * s.dy) * s.inv_d2;
      const double h = std::abs(wx * s.dy - wy * s.dx) * s.inv_len;
      f = std::clamp(f0 + s.taper * h, 0.0, 1.0);
    }
    const double ex = wx - f * s.dx, ey = wy - f * s.dy;
    const double x = s.rk + f * s.dr - std::sqrt(ex * ex + ey * ey);
    if (x > best[u]) {
      best[u] = x;
      fb[u] = f;
      kb[u] = s.k;
    }
  }
}

/// scan_scalar four columns at a time. Every operation is the scalar one's
/// IEEE operation in the same order (no FMA; the clamp and the compare as
/// ordered compares and blends, NaN and -0 included), so the bits are the same.
[[gnu::target("avx2")]] void scan_avx2(const SegmentScan& s, double wy, int a, int b, double* best, double* fb,
                                        double* kb) {
  const __m256d px = _mm256_set1_pd(s.px), dx = _mm256_set1_pd(s.dx), dy = _mm256_set1_pd(s.dy);
  const __m256d inv_d2 = _mm256_set1_pd(s.inv_d2), inv_len = _mm256_set1_pd(s.inv_len);
  const __m256d taper = _mm256_set1_pd(s.taper), rk = _mm256_set1_pd(s.rk), dr = _mm256_set1_pd(s.dr);
  const __m256d kk = _mm256_set1_pd(s.k), wyv = _mm256_set1_pd(wy), ffix = _mm256_set1_pd(s.f_fixed);
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), half = _mm256_set1_pd(0.5);
  const __m256d lanes = _mm256_set_pd(3.0, 2.0, 1.0, 0.0);
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
  const __m256d wydx = _mm256_mul_pd(wyv, dx), wydy = _mm256_mul_pd(wyv, dy);
  // The last step's lanes past b read and write back the columns after b
  // unchanged (the row buffers have kScanPad spare columns).
  const __m256d last = _mm256_set1_pd(static_cast<double>(b));
  for (int u = a; u <= b; u += 4) {
    const __m256d uu = _mm256_add_pd(_mm256_set1_pd(static_cast<double>(u)), lanes);  // exact integers
    const __m256d wx = _mm256_sub_pd(_mm256_add_pd(uu, half), px);
    __m256d f = ffix;
    if (!s.dominated) {
      const __m256d f0 = _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(wx, dx), wydy), inv_d2);
      const __m256d h = _mm256_mul_pd(_mm256_and_pd(_mm256_sub_pd(_mm256_mul_pd(wx, dy), wydx), abs_mask), inv_len);
      const __m256d fu = _mm256_add_pd(f0, _mm256_mul_pd(taper, h));
      // std::clamp(fu, 0, 1): fu < 0 ? 0 : (1 < fu ? 1 : fu)
      f = _mm256_blendv_pd(fu, one, _mm256_cmp_pd(one, fu, _CMP_LT_OQ));
      f = _mm256_blendv_pd(f, zero, _mm256_cmp_pd(fu, zero, _CMP_LT_OQ));
    }
    const __m256d ex = _mm256_sub_pd(wx, _mm256_mul_pd(f, dx));
    const __m256d ey = _mm256_sub_pd(wyv, _mm256_mul_pd(f, dy));
    const __m256d d = _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(ex, ex), _mm256_mul_pd(ey, ey)));
    const __m256d x = _mm256_sub_pd(_mm256_add_pd(rk, _mm256_mul_pd(f, dr)), d);
    const __m256d old = _mm256_loadu_pd(best + u);
    const __m256d better = _mm256_and_pd(_mm256_cmp_pd(x, old, _CMP_GT_OQ), _mm256_cmp_pd(uu, last, _CMP_LE_OQ));
    _mm256_storeu_pd(best + u, _mm256_blendv_pd(old, x, better));
    _mm256_storeu_pd(fb + u, _mm256_blendv_pd(_mm256_loadu_pd(fb + u), f, better));
    _mm256_storeu_pd(kb + u, _mm256_blendv_pd(_mm256_loadu_pd(kb + u), kk, better));
  }
}

/// Whether to run the AVX2 forms: asked for (RenderOptions::simd) and the
/// CPU has AVX2. Either way the bits are the same.
bool use_avx2(bool simd) { return simd && cpu_has_avx2(); }

/// The vector scan where use_avx2 says so.
void scan_segment(const SegmentScan& s, double wy, int a, int b, RowScratch& rs, bool simd) {
  if (use_avx2(simd))
    scan_avx2(s, wy, a, b, rs.best.data(), rs.f.data(), rs.k.data());
  else
    scan_scalar(s, wy, a, b, rs.best.data(), rs.f.data(), rs.k.data());
}

/// Scatters the segments of `g` over row v: best[u] = max_k X_k(q) (eq. X).
/// Returns the touched column range in ulo..uhi (empty if ulo > uhi).
void raster_row(const Footprint& g, int v, RowScratch& rs, int& ulo, int& uhi, bool simd) {
  const double qv = v + 0.5;
  ulo = std::numeric_limits<int>::max();
  uhi = std::numeric_limits<int>::min();
  for (int k = 0; k < kSegments; ++k) {
    if (qv < g.bv0[k] || qv > g.bv1[k]) continue;
    const double dy = qv - g.mid[k].y;
    const double h2 = g.rb2[k] - dy * dy;
    if (h2 <= 0.0) continue;
    const double hw = std::sqrt(h2);
    const double lo = std::max(g.mid[k].x - hw, g.bu0[k]);
    const double hi = std::min(g.mid[k].x + hw, g.bu1[k]);
    const int a = std::max(g.u0, static_cast<int>(std::ceil(lo - 0.5)));
    const int b = std::min(g.u1, static_cast<int>(std::floor(hi - 0.5)));
    if (a > b) continue;
    ulo = std::min(ulo, a);
    uhi = std::max(uhi, b);
    const SegmentScan s{g.P[k].x,   g.P[k].y, g.D[k].x, g.D[k].y,         g.inv_d2[k],
                        g.inv_len[k], g.taper[k], g.r[k], g.dr[k], static_cast<double>(k),
                        g.dominated[k] != 0, g.dominated[k] > 0 ? 1.0 : 0.0};
    scan_segment(s, qv - s.py, a, b, rs, simd);
  }
}

/// The stroke's paint at each column [a, b] of row v from the scan's winner
/// there (rs.best, rs.f, rs.k): the soft edge, the stroke coordinate, the
/// paint load, alpha and what the tape keeps. Columns the scan did not reach
/// (best = -inf) get finite values the caller ignores.
void shade_row_scalar(const Footprint& g, const ModelConstants& mc, int v, int a, int b, RowScratch& rs) {
  const double inv_e = 1.0 / mc.edge_px;
  const double qv = v + 0.5;
  const double dmin = std::numeric_limits<double>::min();
  for (int u = a; u <= b; ++u) {
    const double X = rs.best[u];
    // Soft edge: the logistic in X / e, cut at -kEdgeCut and renormalised.
    const double sig = 1.0 / (1.0 + sfrida::detail::exp_reproducible(-X * inv_e));
    const double edge = (sig - mc.sig0) * mc.inv_one_minus_sig0;
    // Stroke coordinate t: the pixel centre projected on the chord (eq. t).
    const double w0x = (u + 0.5) - g.P[0].x, w0y = qv - g.P[0].y;
    const double traw = (w0x * g.E.x + w0y * g.E.y) * g.inv_e2;
    const bool interior = traw > 0.0 && traw < 1.0;
    const double t = std::clamp(traw, 0.0, 1.0);
    const double tau = t * kSegments;
    const int j = std::min(static_cast<int>(tau), kSegments - 1);
    const double frac = tau - j;
    // Paint load after arc length s (eq. load).
    const double s = g.cum[j] + frac * g.len[j];
    const double ol = mc.opacity * sfrida::detail::exp_reproducible(-mc.depletion_px * s);
    rs.alpha[u] = ol * edge;
    rs.dadx[u] = ol * sig * (1.0 - sig) * mc.inv_one_minus_sig0 * inv_e;
    rs.frac[u] = frac;
    rs.jcode[u] = interior ? j : -(j + 1);
    // The winner's offset and distance, as the scan computed them; the
    // division by max(d, DBL_MIN) as the vector code does it (d > 0 implies
    // d >= DBL_MIN, so the max changes nothing).
    const int k = static_cast<int>(rs.k[u]);
    const double f = rs.f[u];
    const double ex = ((u + 0.5) - g.P[k].x) - f * g.D[k].x, ey = (qv - g.P[k].y) - f * g.D[k].y;
    const double d = std::sqrt(ex * ex + ey * ey);
    const double inv_d = 1.0 / (d < dmin ? dmin : d);
    rs.nx[u] = d > 0.0 ? ex * inv_d : 0.0;
    rs.ny[u] = d > 0.0 ? ey * inv_d : 0.0;
  }
}

/// exp_reproducible on four lanes, operation for operation.
[[gnu::target("avx2")]] inline __m256d exp_avx2(__m256d x) {
  const __m256d lo = _mm256_set1_pd(-sfrida::detail::kExpLimit), hi = _mm256_set1_pd(sfrida::detail::kExpLimit);
  x = _mm256_blendv_pd(x, lo, _mm256_cmp_pd(x, lo, _CMP_LT_OQ));
  x = _mm256_blendv_pd(x, hi, _mm256_cmp_pd(hi, x, _CMP_LT_OQ));
  const __m256d shift = _mm256_set1_pd(sfrida::detail::kExpShift);
  const __m256d shifted = _mm256_add_pd(_mm256_mul_pd(x, _mm256_set1_pd(sfrida::detail::kExpLog2e)), shift);
  const __m256d n = _mm256_sub_pd(shifted, shift);
  const __m256d r = _mm256_sub_pd(_mm256_sub_pd(x, _mm256_mul_pd(n, _mm256_set1_pd(sfrida::detail::kExpLn2Hi))),
                                  _mm256_mul_pd(n, _mm256_set1_pd(sfrida::detail::kExpLn2Lo)));
  // sfrida::detail::exp_taylor_estrin, step for step.
  const auto& k = sfrida::detail::kExpTaylor;
  const __m256d r2 = _mm256_mul_pd(r, r), r4 = _mm256_mul_pd(r2, r2), r8 = _mm256_mul_pd(r4, r4);
  __m256d q[7];
  for (int i = 0; i < 7; ++i)
    q[i] = _mm256_add_pd(_mm256_set1_pd(k[2 * i]), _mm256_mul_pd(_mm256_set1_pd(k[2 * i + 1]), r));
  const __m256d s0 = _mm256_add_pd(q[0], _mm256_mul_pd(q[1], r2)), s1 = _mm256_add_pd(q[2], _mm256_mul_pd(q[3], r2));
  const __m256d s2 = _mm256_add_pd(q[4], _mm256_mul_pd(q[5], r2));
  const __m256d t0 = _mm256_add_pd(s0, _mm256_mul_pd(s1, r4)), t1 = _mm256_add_pd(s2, _mm256_mul_pd(q[6], r4));
  const __m256d p = _mm256_add_pd(t0, _mm256_mul_pd(t1, r8));
  const __m256i bits = _mm256_slli_epi64(_mm256_add_epi64(_mm256_castpd_si256(shifted), _mm256_set1_epi64x(1023)), 52);
  return _mm256_mul_pd(p, _mm256_castsi256_pd(bits));
}

/// base[idx] on four lanes. The masked form with an explicit source: the
/// plain one's undefined source trips GCC 12's maybe-uninitialized warning.
[[gnu::target("avx2")]] inline __m256d gather(const double* base, __m128i idx) {
  const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  return _mm256_mask_i32gather_pd(_mm256_setzero_pd(), base, idx, all, 8);
}

/// shade_row_scalar four columns at a time, with the same operations in the
/// same order (no FMA; clamps and selections as ordered compares and
/// blends; the tables read with gathers), so the bits are the same. The last
/// step's lanes past b compute on the row buffers' spare columns.
[[gnu::target("avx2")]] void shade_row_avx2(const Footprint& g, const ModelConstants& mc, int v, int a, int b,
                                             RowScratch& rs) {
  const double inv_e_s = 1.0 / mc.edge_px;
  const double qv_s = v + 0.5;
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), half = _mm256_set1_pd(0.5);
  const __m256d sign = _mm256_set1_pd(-0.0);
  const __m256d lanes = _mm256_set_pd(3.0, 2.0, 1.0, 0.0);
  const __m256d inv_e = _mm256_set1_pd(inv_e_s), sig0 = _mm256_set1_pd(mc.sig0);
  const __m256d inv1ms0 = _mm256_set1_pd(mc.inv_one_minus_sig0);
  const __m256d p0x = _mm256_set1_pd(g.P[0].x), w0y = _mm256_set1_pd(qv_s - g.P[0].y);
  const __m256d Ex = _mm256_set1_pd(g.E.x), Ey = _mm256_set1_pd(g.E.y), inv_e2 = _mm256_set1_pd(g.inv_e2);
  const __m256d segs = _mm256_set1_pd(static_cast<double>(kSegments));
  const __m128i last_seg = _mm_set1_epi32(kSegments - 1);
  const __m256d opacity = _mm256_set1_pd(mc.opacity), neg_dep = _mm256_set1_pd(-mc.depletion_px);
  const __m256d qv = _mm256_set1_pd(qv_s), dmin = _mm256_set1_pd(std::numeric_limits<double>::min());
  const __m256d minus_one = _mm256_set1_pd(-1.0);
  const double* px = &g.P[0].x;  // P[k].x at 2 k, P[k].y at 2 k + 1
  const double* dx = &g.D[0].x;
  for (int u = a; u <= b; u += 4) {
    const __m256d uc = _mm256_add_pd(_mm256_add_pd(_mm256_set1_pd(static_cast<double>(u)), lanes), half);
    const __m256d X = _mm256_loadu_pd(rs.best.data() + u);
    const __m256d e1 = exp_avx2(_mm256_mul_pd(_mm256_xor_pd(X, sign), inv_e));
    const __m256d sig = _mm256_div_pd(one, _mm256_add_pd(one, e1));
    const __m256d edge = _mm256_mul_pd(_mm256_sub_pd(sig, sig0), inv1ms0);
    const __m256d w0x = _mm256_sub_pd(uc, p0x);
    const __m256d traw = _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(w0x, Ex), _mm256_mul_pd(w0y, Ey)), inv_e2);
    const __m256d interior = _mm256_and_pd(_mm256_cmp_pd(traw, zero, _CMP_GT_OQ), _mm256_cmp_pd(traw, one, _CMP_LT_OQ));
    // std::clamp(traw, 0, 1): traw < 0 ? 0 : (1 < traw ? 1 : traw)
    __m256d t = _mm256_blendv_pd(traw, one, _mm256_cmp_pd(one, traw, _CMP_LT_OQ));
    t = _mm256_blendv_pd(t, zero, _mm256_cmp_pd(traw, zero, _CMP_LT_OQ));
    const __m256d tau = _mm256_mul_pd(t, segs);
    const __m128i j = _mm_min_epi32(_mm256_cvttpd_epi32(tau), last_seg);
    const __m256d jd = _mm256_cvtepi32_pd(j);
    const __m256d frac = _mm256_sub_pd(tau, jd);
    const __m256d cum = gather(g.cum.data(), j), len = gather(g.len.data(), j);
    const __m256d s = _mm256_add_pd(cum, _mm256_mul_pd(frac, len));
    const __m256d ol = _mm256_mul_pd(opacity, exp_avx2(_mm256_mul_pd(neg_dep, s)));
    _mm256_storeu_pd(rs.alpha.data() + u, _mm256_mul_pd(ol, edge));
    const __m256d dadx = _mm256_mul_pd(
        _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(ol, sig), _mm256_sub_pd(one, sig)), inv1ms0), inv_e);
    _mm256_storeu_pd(rs.dadx.data() + u, dadx);
    _mm256_storeu_pd(rs.frac.data() + u, frac);
    // interior ? j : -(j + 1), exact in doubles
    const __m256d jcode = _mm256_blendv_pd(_mm256_sub_pd(minus_one, jd), jd, interior);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(rs.jcode.data() + u), _mm256_cvttpd_epi32(jcode));
    const __m128i k2 = _mm_slli_epi32(_mm256_cvttpd_epi32(_mm256_loadu_pd(rs.k.data() + u)), 1);
    const __m256d f = _mm256_loadu_pd(rs.f.data() + u);
    const __m256d pkx = gather(px, k2), pky = gather(px + 1, k2);
    const __m256d dkx = gather(dx, k2), dky = gather(dx + 1, k2);
    const __m256d ex = _mm256_sub_pd(_mm256_sub_pd(uc, pkx), _mm256_mul_pd(f, dkx));
    const __m256d ey = _mm256_sub_pd(_mm256_sub_pd(qv, pky), _mm256_mul_pd(f, dky));
    const __m256d d = _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(ex, ex), _mm256_mul_pd(ey, ey)));
    const __m256d inv_d = _mm256_div_pd(one, _mm256_blendv_pd(d, dmin, _mm256_cmp_pd(d, dmin, _CMP_LT_OQ)));
    const __m256d pos = _mm256_cmp_pd(d, zero, _CMP_GT_OQ);
    _mm256_storeu_pd(rs.nx.data() + u, _mm256_and_pd(pos, _mm256_mul_pd(ex, inv_d)));
    _mm256_storeu_pd(rs.ny.data() + u, _mm256_and_pd(pos, _mm256_mul_pd(ey, inv_d)));
  }
}

void shade_row(const Footprint& g, const ModelConstants& mc, int v, int a, int b, RowScratch& rs, bool simd) {
  if (use_avx2(simd))
    shade_row_avx2(g, mc, v, a, b, rs);
  else
    shade_row_scalar(g, mc, v, a, b, rs);
}

/// Composites, in plan order, every stroke touching rows [v0, v1) into `rgb`
/// (already holding the background there). Records the pass when `band` is given.
void raster_band(std::span<const Footprint> geo, const ModelConstants& mc, int width, int v0, int v1,
                 std::vector<double>& rgb, RowScratch& rs, Band* band, bool simd) {
  const double inf = std::numeric_limits<double>::infinity();
  if (band) {
    band->records.clear();
    band->spans.clear();
  }
  for (std::size_t si = 0; si < geo.size(); ++si) {
    const Footprint& g = geo[si];
    if (!g.visible || g.v1 < v0 || g.v0 >= v1) continue;
    const std::size_t begin = band ? band->records.size() : 0;
    const double cr = g.color.r, cg = g.color.g, cb = g.color.b;
    for (int v = std::max(v0, g.v0); v <= std::min(v1 - 1, g.v1); ++v) {
      int ulo = 0, uhi = -1;
      raster_row(g, v, rs, ulo, uhi, simd);
      if (ulo > uhi) continue;
      shade_row(g, mc, v, ulo, uhi, rs, simd);
      for (int u = ulo; u <= uhi; ++u) {
        const double X = rs.best[u];
        rs.best[u] = -inf;
        if (!(X > -mc.cut_px)) continue;
        const double alpha = rs.alpha[u];
        const std::size_t p = static_cast<std::size_t>(v) * width + u;
        double* c = &rgb[3 * p];
        if (band) {
          PixelRecord rec;
          rec.f = rs.f[u];
          rec.nx = rs.nx[u];
          rec.ny = rs.ny[u];
          rec.frac = rs.frac[u];
          rec.alpha = alpha;
          rec.dadx = rs.dadx[u];
          rec.pre[0] = c[0];
          rec.pre[1] = c[1];
          rec.pre[2] = c[2];
          rec.u = static_cast<std::uint16_t>(u);
          rec.v = static_cast<std::uint16_t>(v);
          rec.k = static_cast<std::int16_t>(rs.k[u]);
          rec.j = static_cast<std::int16_t>(rs.jcode[u]);
          band->records.push_back(rec);
        }
        const double keep = 1.0 - alpha;
        c[0] = c[0] * keep + alpha * cr;
        c[1] = c[1] * keep + alpha * cg;
        c[2] = c[2] * keep + alpha * cb;
      }
    }
    if (band && band->records.size() > begin) band->spans.push_back(Span{static_cast<int>(si), begin, band->records.size()});
  }
}

/// Reverse-mode pass over one band: walks its strokes backwards, un-doing the
/// compositing's effect on d(loss)/d(color) and accumulating each stroke's
/// gradients on its intermediate variables.
void backward_band(std::span<const Footprint> geo, const ModelConstants& mc, int width, Band& band,
                   std::span<const double> dloss) {
  const std::size_t off = 3 * static_cast<std::size_t>(band.v0) * width;
  const std::size_t n = 3 * static_cast<std::size_t>(band.v1 - band.v0) * width;
  band.G.assign(dloss.begin() + static_cast<std::ptrdiff_t>(off),
                dloss.begin() + static_cast<std::ptrdiff_t>(off + n));
  band.accum.assign(band.spans.size(), Accum{});
  const double dep = mc.depletion_px;
  for (std::size_t si = band.spans.size(); si-- > 0;) {
    const Span& sp = band.spans[si];
    const Footprint& g = geo[static_cast<std::size_t>(sp.stroke)];
    double* a = band.accum[si].v.data();
    const double col[3] = {g.color.r, g.color.g, g.color.b};
    double gc0 = 0.0, gc1 = 0.0, gc2 = 0.0, tAx = 0.0, tAy = 0.0, tB = 0.0, tC = 0.0;
    for (std::size_t i = sp.begin; i < sp.end; ++i) {
      const PixelRecord& r = band.records[i];
      const std::size_t pix = static_cast<std::size_t>(r.v) * width + r.u;
      double* G = &band.G[3 * pix - off];
      const double al = r.alpha;
      const double dLda = G[0] * (col[0] - r.pre[0]) + G[1] * (col[1] - r.pre[1]) + G[2] * (col[2] - r.pre[2]);
      gc0 += G[0] * al;
      gc1 += G[1] * al;
      gc2 += G[2] * al;
      const double keep = 1.0 - al;
      G[0] *= keep;
      G[1] *= keep;
      G[2] *= keep;
      // Through X = r(f) - d at the maximising segment (envelope theorem).
      const double gX = dLda * r.dadx;
      const int k = r.k;
      const double w1 = gX * r.f, w0 = gX - w1;
      a[Accum::kGr + k] += w0;
      a[Accum::kGr + k + 1] += w1;
      a[Accum::kGp + 2 * k] += w0 * r.nx;
      a[Accum::kGp + 2 * k + 1] += w0 * r.ny;
      a[Accum::kGp + 2 * k + 2] += w1 * r.nx;
      a[Accum::kGp + 2 * k + 3] += w1 * r.ny;
      // Through the load: d(alpha)/ds = -depletion * alpha.
      const double gs = -dLda * dep * al;
      const bool interior = r.j >= 0;
      const int j = interior ? r.j : -r.j - 1;
      a[Accum::kGs + j] += gs;
      a[Accum::kGl + j] += gs * r.frac;
      if (interior) {
        const double gt = gs * g.len[static_cast<std::size_t>(j)] * kSegments;
        const double t = (j + r.frac) / kSegments;
        const int v = r.v, u = r.u;
        tAx += gt * ((u + 0.5) - g.P[0].x);
        tAy += gt * ((v + 0.5) - g.P[0].y);
        tB += gt * t;
        tC += gt;
      }
    }
    a[Accum::kGcol] += gc0;
    a[Accum::kGcol + 1] += gc1;
    a[Accum::kGcol + 2] += gc2;
    a[Accum::kT] += tAx;
    a[Accum::kT + 1] += tAy;
    a[Accum::kT + 2] += tB;
    a[Accum::kT + 3] += tC;
  }
}

/// Maps the accumulated intermediate gradients of one stroke to its parameters.
StrokeGradient to_parameters(const Footprint& g, const Accum& acc) {
  std::array<V2, kPoints> gP;
  for (int i = 0; i < kPoints; ++i) gP[i] = {acc.v[Accum::kGp + 2 * i], acc.v[Accum::kGp + 2 * i + 1]};
  // t = (q - P0).E / |E|^2 with E = P_N - P_0:
  //   sum gt dt/dP_N = (A - 2 B E) / |E|^2,  sum gt dt/dP_0 = (-C E - A + 2 B E) / |E|^2.
  const double Ax = acc.v[Accum::kT], Ay = acc.v[Accum::kT + 1], B = acc.v[Accum::kT + 2], C = acc.v[Accum::kT + 3];
  gP[kSegments].x += (Ax - 2.0 * B * g.E.x) * g.inv_e2;
  gP[kSegments].y += (Ay - 2.0 * B * g.E.y) * g.inv_e2;
  gP[0].x += (-C * g.E.x - Ax + 2.0 * B * g.E.x) * g.inv_e2;
  gP[0].y += (-C * g.E.y - Ay + 2.0 * B * g.E.y) * g.inv_e2;
  // Arc length: s = S_j + frac len_j with S_j = sum_{i<j} len_i.
  double suffix = 0.0;
  for (int i = kSegments - 1; i >= 0; --i) {
    const double gl = acc.v[Accum::kGl + i] + suffix;
    suffix += acc.v[Accum::kGs + i];
    const double ux = g.D[i].x * g.inv_len[i], uy = g.D[i].y * g.inv_len[i];
    gP[i + 1].x += gl * ux;
    gP[i + 1].y += gl * uy;
    gP[i].x -= gl * ux;
    gP[i].y -= gl * uy;
  }
  std::array<double, detail::kGeomParams> gp{};
  for (int q = 0; q < detail::kGeomParams; ++q)
    for (int i = 0; i < kPoints; ++i) gp[q] += gP[i].x * g.dP[q][i].x + gP[i].y * g.dP[q][i].y;
  double gz = 0.0;
  double glength = 0.0;  // through the width profile (depth_lead, tapers, off-tracking)
  double gbend = 0.0;    // through the off-tracking's growth
  for (int i = 0; i < kPoints; ++i) {
    gz += acc.v[Accum::kGr + i] * g.dr_dz[i];
    glength += acc.v[Accum::kGr + i] * g.dr_dlength[i];
    gbend += acc.v[Accum::kGr + i] * g.dr_dbend[i];
  }
  StrokeGradient out;
  out.x = gp[detail::kPx];
  out.y = gp[detail::kPy];
  out.angle = gp[detail::kPangle];
  out.length = gp[detail::kPlength] + glength;
  out.bend = gp[detail::kPbend] + gbend;
  out.z = gz + gp[detail::kPz];
  out.color = {acc.v[Accum::kGcol], acc.v[Accum::kGcol + 1], acc.v[Accum::kGcol + 2]};
  return out;
}

void check_background(const CanvasRaster& raster, const Image& background) {
  if (background.width != raster.width_px || background.height != raster.height_px ||
      background.rgb.size() != 3 * static_cast<std::size_t>(raster.width_px) * raster.height_px)
    throw std::invalid_argument("StrokeRenderer: background is " + std::to_string(background.width) + "x" +
                                std::to_string(background.height) + ", the raster " +
                                std::to_string(raster.width_px) + "x" + std::to_string(raster.height_px));
}

}  // namespace

struct StrokeRenderer::Tape {
  ModelConstants mc{};
  /// Started once: a pass at 256 px takes a few milliseconds, and starting
  /// threads for each would be a visible part of it.
  std::unique_ptr<ThreadPool> pool;
  std::vector<Footprint> geo;
  std::vector<Band> bands;
  std::vector<RowScratch> scratch;
  std::vector<Accum> stroke_acc;
  Image image;
  bool valid{false};
};

StrokeRenderer::StrokeRenderer(const CanvasRaster& raster, const BrushModel& model, RenderOptions options)
    : raster_(raster), model_(model), options_(options), tape_(std::make_shared<Tape>()) {
  if (raster_.width_px < 1 || raster_.height_px < 1)
    throw std::invalid_argument("StrokeRenderer: the raster must have at least one pixel");
  if (raster_.width_px > kMaxSide || raster_.height_px > kMaxSide)
    throw std::invalid_argument("StrokeRenderer: the raster is " + std::to_string(raster_.width_px) + "x" +
                                std::to_string(raster_.height_px) + " px, at most " + std::to_string(kMaxSide) +
                                " px a side");
  tape_->mc = detail::model_constants(raster_, model_);
  const int nb = band_count(raster_.height_px);
  tape_->pool = std::make_unique<ThreadPool>(std::min(resolve_threads(options_.threads), nb));
  tape_->bands.resize(static_cast<std::size_t>(nb));
  for (int b = 0; b < nb; ++b) {
    tape_->bands[b].v0 = b * kBandRows;
    tape_->bands[b].v1 = std::min(raster_.height_px, (b + 1) * kBandRows);
  }
  tape_->scratch.resize(static_cast<std::size_t>(tape_->pool->threads()));
}

const Image& StrokeRenderer::forward(std::span<const Stroke> strokes, const Image& background) {
  check_background(raster_, background);
  Tape& tp = *tape_;
  tp.valid = false;
  tp.geo.resize(strokes.size());
  for_each_stroke(*tp.pool, strokes.size(),
                  [&](std::size_t i) { detail::build_footprint(strokes[i], raster_, model_, tp.mc, tp.geo[i]); });
  tp.image.width = background.width;
  tp.image.height = background.height;
  tp.image.rgb.resize(background.rgb.size());  // same size each iteration: no reallocation
  const int W = raster_.width_px;
  tp.pool->run(static_cast<int>(tp.bands.size()), [&](int b, int worker) {
    RowScratch& rs = tp.scratch[static_cast<std::size_t>(worker)];
    rs.ensure(W);
    Band& band = tp.bands[static_cast<std::size_t>(b)];
    // Each band starts from its rows of the background.
    const std::size_t begin = 3 * static_cast<std::size_t>(band.v0) * W, end = 3 * static_cast<std::size_t>(band.v1) * W;
    std::copy(background.rgb.begin() + static_cast<std::ptrdiff_t>(begin),
              background.rgb.begin() + static_cast<std::ptrdiff_t>(end),
              tp.image.rgb.begin() + static_cast<std::ptrdiff_t>(begin));
    raster_band(tp.geo, tp.mc, W, band.v0, band.v1, tp.image.rgb, rs, &band, options_.simd);
  });
  tp.valid = true;
  return tp.image;
}

std::vector<StrokeGradient> StrokeRenderer::backward(std::span<const double> dloss_dimage) {
  Tape& tp = *tape_;
  if (!tp.valid) throw std::logic_error("StrokeRenderer::backward called before forward");
  if (dloss_dimage.size() != tp.image.rgb.size())
    throw std::invalid_argument("StrokeRenderer::backward: d(loss)/d(image) has " +
                                std::to_string(dloss_dimage.size()) + " values, the image " +
                                std::to_string(tp.image.rgb.size()));
  const int W = raster_.width_px;
  tp.pool->run(static_cast<int>(tp.bands.size()), [&](int b, int) {
    backward_band(tp.geo, tp.mc, W, tp.bands[static_cast<std::size_t>(b)], dloss_dimage);
  });
  // Sum the bands' partial gradients in band order: independent of the threads.
  tp.stroke_acc.assign(tp.geo.size(), Accum{});
  for (const Band& band : tp.bands)
    for (std::size_t si = 0; si < band.spans.size(); ++si) {
      auto& dst = tp.stroke_acc[static_cast<std::size_t>(band.spans[si].stroke)].v;
      const auto& src = band.accum[si].v;
      for (int q = 0; q < Accum::kSize; ++q) dst[q] += src[q];
    }
  std::vector<StrokeGradient> out(tp.geo.size());
  for_each_stroke(*tp.pool, tp.geo.size(), [&](std::size_t i) {
    if (tp.geo[i].visible) out[i] = to_parameters(tp.geo[i], tp.stroke_acc[i]);
  });
  return out;
}

Image StrokeRenderer::render(std::span<const Stroke> strokes, const Image& background) const {
  check_background(raster_, background);
  const ModelConstants mc = detail::model_constants(raster_, model_);
  std::vector<Footprint> geo(strokes.size());
  for (std::size_t i = 0; i < strokes.size(); ++i) detail::build_footprint(strokes[i], raster_, model_, mc, geo[i]);
  Image image = background;
  const int W = raster_.width_px;
  const int nb = band_count(raster_.height_px);
  // No tape here (const, stateless): a pool for this one call.
  ThreadPool pool(std::min(resolve_threads(options_.threads), nb));
  std::vector<RowScratch> scratch(static_cast<std::size_t>(pool.threads()));
  pool.run(nb, [&](int b, int worker) {
    RowScratch& rs = scratch[static_cast<std::size_t>(worker)];
    rs.ensure(W);
    raster_band(geo, mc, W, b * kBandRows, std::min(raster_.height_px, (b + 1) * kBandRows), image.rgb, rs, nullptr,
                options_.simd);
  });
  return image;
}

}  // namespace sfrida::planner
