#pragma once
// Private: the analysis frame and the blur the guidance terms build on.
// Every image-side guidance term (shared-space descriptors, E_img, color
// goals, sketch edges, style statistics) reads the painting on an *analysis
// frame*: an area-averaged copy 128..255 px wide (integer box factor
// max(1, width / 128); like CLIP's fixed input size). Each term builds it
// into its workspace (guidance_buffers.hpp) with table-driven sRGB -> CIELAB: cubic Hermite tables of the curved parts of the sRGB
// decoding and of the CIELAB f(t) (max error against lab_image.cpp's exact
// conversion 1e-6 in L*, 3e-6 in a*, b*), whose derivative is the exact
// derivative of the tabulated function, so gradients stay consistent.
#include <algorithm>
#include <array>
#include <memory>
#include <span>
#include <vector>

#include "sfrida/core/image.hpp"
#include "sfrida/guidance/image_descriptors.hpp"
#include "sfrida/guidance/lab_image.hpp"

namespace sfrida::planner::detail {

/// A cubic Hermite table of a smooth function on [lo, hi]: values and slopes
/// at N + 1 knots. The interpolant is C1; eval() returns its value and its
/// own exact derivative (so a gradient through it is consistent with its values).
template <int N>
struct CubicTable {
  double lo{}, inv_step{};
  // Per interval, the cubic c0 + c1 t + c2 t^2 + c3 t^3 in t in [0, 1].
  std::array<std::array<double, 4>, N> c{};

  template <class F>
  CubicTable(double low, double hi, F f) : lo(low), inv_step(N / (hi - low)) {
    const double step = (hi - lo) / N;
    double y0 = 0.0, d0 = 0.0;
    f(lo, y0, d0);
    for (int i = 0; i < N; ++i) {
      double y1 = 0.0, d1 = 0.0;
      f(lo + (i + 1) * step, y1, d1);
      const double m0 = d0 * step, m1 = d1 * step;  // slopes in t
      c[i] = {y0, m0, 3.0 * (y1 - y0) - 2.0 * m0 - m1, 2.0 * (y0 - y1) + m0 + m1};
      y0 = y1;
      d0 = d1;
    }
  }
  // x in [lo, hi] (callers clamp).
  inline void eval(double x, double& v, double& dv) const {
    const double s = (x - lo) * inv_step;
    const int i = std::min(static_cast<int>(s), N - 1);
    const double t = s - i;
    const auto& k = c[static_cast<std::size_t>(i)];
    v = ((k[3] * t + k[2]) * t + k[1]) * t + k[0];
    dv = ((3.0 * k[3] * t + 2.0 * k[2]) * t + k[1]) * inv_step;
  }
};

/// Width the analysis frame aims at [px].
inline constexpr int kAnalysisWidth = 128;

/// Integer box factor for an image `width` px wide: max(1, width / 128).
int analysis_factor(int width);

/// CIELAB of n sRGB pixels given as planes R, G, B (clamped to [0, 1], zero
/// slope outside) through the tables, into L, A, Bs, and the Jacobians
/// d(L,a,b)/d(r,g,b) row-major into J. simd: the AVX2 form where the CPU has
/// it (the same bits).
void table_lab_row(const double* R, const double* G, const double* B, int n, double* L, double* A, double* Bs,
                   std::array<double, 9>* J, bool simd = true);

/// The analysis frame of a painting.
struct AnalysisFrame {
  int full_width{}, full_height{};
  int factor{1};   ///< box size in full-resolution pixels
  LabImage lab;    ///< the frame in CIELAB (ceil(W/f) x ceil(H/f)); edge boxes may be partial
  std::vector<double> inv_count;  ///< 1 / (full pixels in each box), per frame pixel
};

/// Builds the frame of `painting` into `frame`, reusing its storage; `row`
/// is scratch (one frame row).
void build_analysis_frame(const Image& painting, AnalysisFrame& frame, std::vector<double>& row);

/// Adds `scale` * (box average)^T J^T (dL, da, db) into the full-resolution
/// `grad_rgb`: the gradient of each frame pixel spread evenly over its box.
/// Empty spans count as zero; `row` is scratch (one frame row).
void frame_backward(const AnalysisFrame& frame, std::span<const double> dL, std::span<const double> da,
                    std::span<const double> db, double scale, std::span<double> grad_rgb, std::vector<double>& row);

/// The buffers of blur_sigma1: an intermediate map and the border
/// renormalisation of the last size blurred.
struct BlurBuffers {
  std::vector<double> tmp, scaled, inv_norm_x, inv_norm_y;
  int norm_width{-1}, norm_height{-1};
};

/// Gaussian blur with sigma 1 px (7 taps), renormalised at the borders
/// (separable, without allocations once `buffers` have grown); with
/// `transpose`, its exact adjoint. `x` and `out` are w x h and distinct.
void blur_sigma1(std::span<const double> x, std::span<double> out, int w, int h, bool transpose, BlurBuffers& buffers);

}  // namespace sfrida::planner::detail
