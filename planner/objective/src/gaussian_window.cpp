#include "gaussian_window.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

#include "sfrida/core/cpu_features.hpp"

namespace sfrida::planner::detail {
namespace {

constexpr double kSigma = 1.5;

/// Sample p of n after mirroring at the ends without repeating them
/// (BORDER_REFLECT_101: ... 2 1 | 0 1 2 ... n-1 | n-2 ...), as often as it takes.
int reflect101(int p, int n) {
  if (n == 1) return 0;
  while (p < 0 || p >= n) p = p < 0 ? -p : 2 * (n - 1) - p;
  return p;
}

bool is_plain_row(const AxisWindow& a, int j) {
  const auto& w = gaussian_taps();
  if (a.start[j + 1] - a.start[j] != kWindowTaps) return false;
  for (int k = 0; k < kWindowTaps; ++k) {
    const int e = a.start[j] + k;
    if (a.index[e] != j - kWindowRadius + k || a.weight[e] != w[k]) return false;
  }
  return true;
}

/// The longest run of plain rows: the filters run those in vector form.
void find_plain_rows(AxisWindow& a) {
  a.plain_begin = a.plain_end = 0;
  for (int j = 0; j < a.n;) {
    if (!is_plain_row(a, j)) {
      ++j;
      continue;
    }
    int e = j;
    while (e < a.n && is_plain_row(a, e)) ++e;
    if (e - j > a.plain_end - a.plain_begin) {
      a.plain_begin = j;
      a.plain_end = e;
    }
    j = e;
  }
}

// The passes, written once and compiled twice (plain and AVX2; the same
// operations in the same order per output, so the same bits). Each output
// is its entries' products summed in order from the first.

/// acc = w[0] s[0] + w[1] s[1] + ..., left to right.
template <std::size_t... K>
[[gnu::always_inline]] inline double taps_dot(const double* s, const double* w, std::index_sequence<K...>) {
  double acc = w[0] * s[0];
  ((acc += w[K + 1] * s[K + 1]), ...);
  return acc;
}

using RestTaps = std::make_index_sequence<kWindowTaps - 1>;

/// Along each row: out row v = A in row v.
[[gnu::always_inline]] inline void along_rows_body(const AxisWindow& a, const double* in, double* out, int rows) {
  const double* w = gaussian_taps().data();
  const int n = a.n;
  for (int v = 0; v < rows; ++v) {
    const double* src = in + static_cast<std::ptrdiff_t>(v) * n;
    double* __restrict dst = out + static_cast<std::ptrdiff_t>(v) * n;
    const auto from_entries = [&](int j) {
      double acc = 0.0;
      for (int e = a.start[j]; e < a.start[j + 1]; ++e) acc += a.weight[e] * src[a.index[e]];
      dst[j] = acc;
    };
    for (int j = 0; j < a.plain_begin; ++j) from_entries(j);
    for (int j = a.plain_begin; j < a.plain_end; ++j) dst[j] = taps_dot(src + j - kWindowRadius, w, RestTaps{});
    for (int j = a.plain_end; j < n; ++j) from_entries(j);
  }
}

/// Columns of a block of the column pass: their sums stay in registers
/// while the rows are added in.
constexpr int kColumnBlock = 16;

/// out[c .. c + B) of row j = the sum of row j's entries times in's rows there.
template <int B>
[[gnu::always_inline]] inline void column_block(const AxisWindow& a, int j, const double* in, double* out, int cols,
                                                int c) {
  auto row = [&](int e) { return in + static_cast<std::ptrdiff_t>(a.index[e]) * cols + c; };
  // Every row has an entry (axis_window gives each one at least its taps).
  const int e0 = a.start[j];
  double acc[B];
  for (int b = 0; b < B; ++b) acc[b] = a.weight[e0] * row(e0)[b];
  for (int e = e0 + 1; e < a.start[j + 1]; ++e) {
    const double we = a.weight[e];
    const double* src = row(e);
    for (int b = 0; b < B; ++b) acc[b] += we * src[b];
  }
  double* dst = out + static_cast<std::ptrdiff_t>(j) * cols + c;
  for (int b = 0; b < B; ++b) dst[b] = acc[b];
}

/// Along each column: out row j = the sum of row j's entries times in's rows.
[[gnu::always_inline]] inline void along_cols_body(const AxisWindow& a, const double* in, double* out, int cols) {
  for (int j = 0; j < a.n; ++j) {
    int c = 0;
    for (; c + kColumnBlock <= cols; c += kColumnBlock) column_block<kColumnBlock>(a, j, in, out, cols, c);
    for (; c < cols; ++c) column_block<1>(a, j, in, out, cols, c);
  }
}

void along_rows_plain(const AxisWindow& a, const double* in, double* out, int rows) {
  along_rows_body(a, in, out, rows);
}
[[gnu::target("avx2")]] void along_rows_avx2(const AxisWindow& a, const double* in, double* out, int rows) {
  along_rows_body(a, in, out, rows);
}
void along_cols_plain(const AxisWindow& a, const double* in, double* out, int cols) {
  along_cols_body(a, in, out, cols);
}
[[gnu::target("avx2")]] void along_cols_avx2(const AxisWindow& a, const double* in, double* out, int cols) {
  along_cols_body(a, in, out, cols);
}

}  // namespace

const std::array<double, kWindowTaps>& gaussian_taps() {
  static const std::array<double, kWindowTaps> taps = [] {
    std::array<double, kWindowTaps> t{};
    double sum = 0.0;
    for (int i = 0; i < kWindowTaps; ++i) {
      const double x = i - kWindowRadius;
      t[static_cast<std::size_t>(i)] = std::exp(-x * x / (2.0 * kSigma * kSigma));
      sum += t[static_cast<std::size_t>(i)];
    }
    for (double& v : t) v /= sum;
    return t;
  }();
  return taps;
}

AxisWindow axis_window(int n, bool transpose) {
  if (n < 1) throw std::invalid_argument("gaussian window: " + std::to_string(n) + " samples");
  const auto& w = gaussian_taps();
  // rows[j]: (i, weight) of the forward matrix, the taps in order.
  std::vector<std::vector<std::pair<int, double>>> rows(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < kWindowTaps; ++k)
      rows[static_cast<std::size_t>(j)].emplace_back(reflect101(j - kWindowRadius + k, n), w[static_cast<std::size_t>(k)]);
  if (transpose) {
    // Row i of the transpose: every (j, weight) whose forward row j reads i,
    // one entry per j (a row may read i twice near an end: the weights add),
    // in increasing j.
    std::vector<std::vector<std::pair<int, double>>> t(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j)
      for (const auto& [i, wt] : rows[static_cast<std::size_t>(j)]) {
        auto& ti = t[static_cast<std::size_t>(i)];
        if (!ti.empty() && ti.back().first == j)
          ti.back().second += wt;
        else
          ti.emplace_back(j, wt);
      }
    rows = std::move(t);
  }
  AxisWindow a;
  a.n = n;
  a.start.push_back(0);
  for (const auto& r : rows) {
    for (const auto& [i, wt] : r) {
      a.index.push_back(i);
      a.weight.push_back(wt);
    }
    a.start.push_back(static_cast<int>(a.index.size()));
  }
  find_plain_rows(a);
  return a;
}

GaussianWindow::GaussianWindow(int width, int height, bool simd)
    : cols_(axis_window(width, false)),
      rows_(axis_window(height, false)),
      cols_t_(axis_window(width, true)),
      rows_t_(axis_window(height, true)),
      simd_(simd) {}

void GaussianWindow::run(const AxisWindow& along_rows, const AxisWindow& along_cols, std::span<const double> in,
                         std::span<double> out, std::vector<double>& scratch) const {
  const int w = width(), h = height();
  const std::size_t n = static_cast<std::size_t>(w) * h;
  if (in.size() != n || out.size() != n)
    throw std::invalid_argument("gaussian window: planes of " + std::to_string(in.size()) + " and " +
                                std::to_string(out.size()) + " values for " + std::to_string(w) + " x " +
                                std::to_string(h));
  scratch.resize(n);
  if (simd_ && cpu_has_avx2()) {
    along_rows_avx2(along_rows, in.data(), scratch.data(), h);
    along_cols_avx2(along_cols, scratch.data(), out.data(), w);
  } else {
    along_rows_plain(along_rows, in.data(), scratch.data(), h);
    along_cols_plain(along_cols, scratch.data(), out.data(), w);
  }
}

void GaussianWindow::apply(std::span<const double> in, std::span<double> out, std::vector<double>& scratch) const {
  run(cols_, rows_, in, out, scratch);
}

void GaussianWindow::apply_transpose(std::span<const double> in, std::span<double> out,
                                     std::vector<double>& scratch) const {
  run(cols_t_, rows_t_, in, out, scratch);
}

}  // namespace sfrida::planner::detail
