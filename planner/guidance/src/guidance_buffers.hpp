#pragma once
// Private: what a GuidanceWorkspace holds (docs/guidance.md#the-guidance-workspace).
// One named buffer per use, where the code used to draw numbered per-thread
// scratch slots: the analysis frame of the painting being evaluated, the
// gradient maps on it, and the forward pass of each computation whose
// backward pass reads it.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "guidance_frame.hpp"
#include "sfrida/guidance/guidance_workspace.hpp"
#include "sfrida/guidance/image_descriptors.hpp"
#include "sfrida/guidance/lab_image.hpp"
#include "sfrida/guidance/style_term.hpp"

namespace sfrida::planner::detail {

/// Three maps over the frame's pixels: d(loss)/d(L*), d(loss)/d(a*), d(loss)/d(b*).
struct LabMaps {
  std::vector<double> L, a, b;
  /// Sized to `n` pixels and zeroed (for sums).
  void zeroed(std::size_t n) {
    L.assign(n, 0.0);
    a.assign(n, 0.0);
    b.assign(n, 0.0);
  }
  /// Sized to `n` pixels, contents left (for maps written in full).
  void sized(std::size_t n) {
    L.resize(n);
    a.resize(n);
    b.resize(n);
  }
};

/// What the descriptors' backward pass needs from their forward pass, per
/// pixel: the slopes of the pointwise descriptors and of the two edge
/// descriptors, so the backward pass is a few multiply-adds per pixel.
struct DescriptorPass {
  ImageDescriptors d;
  std::vector<double> dCa, dCb;  // dC/da, dC/db
  std::vector<double> hda, hdb;  // d(hue membership k)/da, /db, k-major (5 n)
  std::vector<double> chroma;    // C* per pixel, summed for the mean chroma
  std::vector<double> hue;       // hue membership k per pixel, k-major (5 n), summed for the hue descriptors
  std::vector<double> ex, ey;    // d(edge density)/d(gx), /d(gy)
  std::vector<double> qx, qy;    // d(diagonality)/d(gx), /d(gy)
  std::vector<double> hx, hy;    // d(horizontality)/d(gx), /d(gy)
  std::vector<double> cx, cy;    // d(coherence)/d(gx), /d(gy)
  std::vector<double> tensor;    // per coherence block: dC/dJxx, dC/dJyy, dC/dJxy (3 per block)
  std::vector<double> block_dm;  // d(coarse contrast)/d(block mean), per block
  std::vector<double> block_inv; // 1 / pixels of each block
};

/// The descriptors of `lab` and their slopes, into `pass`.
void descriptors_forward(const LabImage& lab, DescriptorPass& pass);

/// d(descriptors)/d(L, a, b) contracted with `d_values`, written (not added)
/// into dL, da, db (each lab.pixels() long); `pass` is descriptors_forward's of `lab`.
void descriptors_lab_gradient(const LabImage& lab, const DescriptorPass& pass,
                              std::span<const double, kDescriptorCount> d_values, std::span<double> dL,
                              std::span<double> da, std::span<double> db);

/// The sketch term's pass on the frame's lightness: blurred map b, its
/// central differences gx, gy and the soft edge map e.
struct EdgePass {
  std::vector<double> y, b, gx, gy, e;
};

inline constexpr int kStyleFilters = kStyleChannels / 2;  ///< each gives a positive and a negative channel

/// The style filter bank on one scale of the pyramid, forward and backward.
struct StyleScale {
  using Features = Eigen::Matrix<double, Eigen::Dynamic, kStyleChannels>;
  using Slopes = Eigen::Matrix<double, Eigen::Dynamic, kStyleFilters>;
  int w{}, h{};
  std::vector<double> y, blurred;                    // lightness at this scale and its blur
  std::array<std::vector<double>, kStyleFilters> r;  // responses
  Features F;                                        // rectified responses, n x 10
  Slopes slope;                                      // r / q per response: d(pos)/dr = (1 + r/q) / 2
  std::array<std::vector<double>, kStyleFilters> dr; // backward: d(loss)/d(response)
  std::vector<double> dblur, dy;                     // backward: d(loss)/d(blurred), d(loss)/d(y)
  Features dF;
};

/// The style term's pyramid and statistics of the painting.
struct StylePass {
  std::array<StyleScale, kStyleScales> scales;
  StyleStatistics stats;
  std::vector<double> from_coarser;  // backward: a coarser scale's gradient on the finer blurred map
};

struct GuidanceBuffers {
  AnalysisFrame frame;              // of the painting being evaluated
  std::vector<double> frame_key;    // that painting's pixels (the terms of an evaluation share the frame)
  int key_width{-1}, key_height{-1};
  bool frame_valid{false};
  // Between GuidanceWorkspace::begin_evaluation and finish(): the painting
  // of the evaluation (its pixels' address and count) and whether the frame
  // was built from it. Outside, frames are keyed by frame_key.
  const double* evaluation_pixels{nullptr};
  std::size_t evaluation_size{0};
  bool evaluation_frame{false};
  std::uint64_t frame_builds{0};       // counts the frames built, so that what is derived from one can name it
  std::uint64_t descriptors_frame{0};  // the frame build `descriptors` were computed from (0: none)
  std::vector<double> frame_row;    // one frame row, building the frame and spreading its gradient
  LabMaps lab_grad;                 // d(loss)/d(L*, a*, b*) of the frame: what frame_backward spreads
  bool defer_frame_gradients{false};  // GuidanceWorkspace::set_deferred_gradients
  bool frame_gradient_pending{false}; // `pending` holds a sum not spread yet
  LabMaps pending;                  // the terms' scaled frame gradients, summed, for GuidanceWorkspace::finish
  LabMaps descriptor_grad;          // the descriptors' share, when a term adds it to another share
  std::vector<double> row_weights;  // color goals: the region weight of each frame row
  std::vector<double> goal_nearness;  // color goals: a row of exp(-d^2 / (2 sigma^2)) to one goal
  DescriptorPass descriptors;
  EdgePass edges;
  StylePass style;
  BlurBuffers blur;
};

/// The analysis frame of `painting` in `buffers.frame`: built unless it is
/// already the frame of the same pixels.
const AnalysisFrame& analysis_frame(const Image& painting, GuidanceBuffers& buffers);

/// Adds `scale` * (dL, da, db) (frame gradients; da and db may be empty) to
/// the painting's gradient: at once through frame_backward, or, with
/// deferred gradients, into `buffers.pending`, for GuidanceWorkspace::finish.
void spread_frame_gradient(GuidanceBuffers& buffers, std::span<const double> dL, std::span<const double> da,
                           std::span<const double> db, double scale, std::span<double> grad_image);

/// The descriptors' forward pass of the current frame in `buffers.descriptors`:
/// run unless it already is that frame's.
const DescriptorPass& frame_descriptors(GuidanceBuffers& buffers);

}  // namespace sfrida::planner::detail
