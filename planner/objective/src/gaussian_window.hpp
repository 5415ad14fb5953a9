#pragma once
// Private to the objective: SSIM's window (the 11-tap Gaussian of sigma 1.5
// along both axes, with a mirrored border as OpenCV's BORDER_REFLECT_101)
// and its exact transpose, on planes of doubles. docs/planner.md
// ("The structure term") says why it is ours and not OpenCV's.
#include <array>
#include <span>
#include <vector>

namespace sfrida::planner::detail {

inline constexpr int kWindowRadius = 5;
inline constexpr int kWindowTaps = 2 * kWindowRadius + 1;

/// The kernel: exp(-x^2 / (2 sigma^2)) for x = -5..5, sigma 1.5, normalised.
const std::array<double, kWindowTaps>& gaussian_taps();

/// The window along one axis of n samples as a sparse n x n matrix, row by
/// row: y[j] = sum of w x[i] over row j's entries, in their order. Rows
/// [plain_begin, plain_end) are the kernel's taps over x[j - 5 .. j + 5] in
/// that order; the others (near an end, where the border folds in) list
/// their entries.
struct AxisWindow {
  int n{};
  int plain_begin{}, plain_end{};
  std::vector<int> start;  ///< row j's entries are [start[j], start[j + 1])
  std::vector<int> index;
  std::vector<double> weight;
};

/// The axis window for n samples, or its transpose.
AxisWindow axis_window(int n, bool transpose);

/// G and G^T for planes of one size (row-major, width x height doubles).
class GaussianWindow {
 public:
  GaussianWindow() = default;
  /// simd: run the AVX2 form where the CPU has it (the same bits either way).
  GaussianWindow(int width, int height, bool simd = true);
  int width() const { return cols_.n; }
  int height() const { return rows_.n; }

  /// out = G in. `scratch` holds the pass between the axes (resized here).
  void apply(std::span<const double> in, std::span<double> out, std::vector<double>& scratch) const;
  /// out = G^T in.
  void apply_transpose(std::span<const double> in, std::span<double> out, std::vector<double>& scratch) const;

 private:
  void run(const AxisWindow& along_rows, const AxisWindow& along_cols, std::span<const double> in,
           std::span<double> out, std::vector<double>& scratch) const;
  AxisWindow cols_, rows_;      ///< along a row (x), along a column (y)
  AxisWindow cols_t_, rows_t_;  ///< their transposes
  bool simd_{true};
};

}  // namespace sfrida::planner::detail
