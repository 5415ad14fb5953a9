#include "sfrida/guidance/guidance_workspace.hpp"

#include <cstring>
#include <stdexcept>
#include <vector>

#include "guidance_buffers.hpp"

namespace sfrida::planner {

GuidanceWorkspace::GuidanceWorkspace() : buffers_(std::make_unique<detail::GuidanceBuffers>()) {}
GuidanceWorkspace::~GuidanceWorkspace() = default;
GuidanceWorkspace::GuidanceWorkspace(GuidanceWorkspace&&) noexcept = default;
GuidanceWorkspace& GuidanceWorkspace::operator=(GuidanceWorkspace&&) noexcept = default;

void GuidanceWorkspace::set_deferred_gradients(bool on) { buffers_->defer_frame_gradients = on; }

void GuidanceWorkspace::begin_evaluation(const Image& painting) {
  detail::GuidanceBuffers& b = *buffers_;
  b.evaluation_pixels = painting.rgb.data();
  b.evaluation_size = painting.rgb.size();
  b.evaluation_frame = false;
}

void GuidanceWorkspace::finish(std::span<double> grad_image) {
  detail::GuidanceBuffers& b = *buffers_;
  b.evaluation_pixels = nullptr;  // the evaluation ends here
  b.evaluation_frame = false;
  if (!b.frame_gradient_pending) return;
  b.frame_gradient_pending = false;
  detail::frame_backward(b.frame, b.pending.L, b.pending.a, b.pending.b, 1.0, grad_image, b.frame_row);
}

namespace detail {

const AnalysisFrame& analysis_frame(const Image& painting, GuidanceBuffers& b) {
  const bool in_evaluation = b.evaluation_pixels == painting.rgb.data() && b.evaluation_size == painting.rgb.size();
  if (in_evaluation && b.evaluation_frame && b.frame_valid) return b.frame;
  if (!in_evaluation && b.frame_valid && b.key_width == painting.width && b.key_height == painting.height &&
      b.frame_key.size() == painting.rgb.size() &&
      std::memcmp(b.frame_key.data(), painting.rgb.data(), b.frame_key.size() * sizeof(double)) == 0)
    return b.frame;
  // A pending sum belongs to the frame it was taken on.
  if (b.frame_gradient_pending)
    throw std::logic_error("guidance: a new painting while the last one's gradient is not spread (call finish())");
  b.frame_valid = false;
  if (in_evaluation) {
    // No key: the evaluation says when the painting is the same.
    b.frame_key.clear();
    b.key_width = b.key_height = -1;
    b.evaluation_frame = true;
  } else {
    b.frame_key = painting.rgb;
    b.key_width = painting.width;
    b.key_height = painting.height;
  }
  build_analysis_frame(painting, b.frame, b.frame_row);
  ++b.frame_builds;
  b.frame_valid = true;
  return b.frame;
}

void spread_frame_gradient(GuidanceBuffers& b, std::span<const double> dL, std::span<const double> da,
                           std::span<const double> db, double scale, std::span<double> grad_image) {
  if (!b.defer_frame_gradients) {
    frame_backward(b.frame, dL, da, db, scale, grad_image, b.frame_row);
    return;
  }
  const std::size_t n = b.frame.lab.pixels();
  if (!b.frame_gradient_pending) {
    b.pending.zeroed(n);
    b.frame_gradient_pending = true;
  }
  const auto add = [&](std::vector<double>& sum, std::span<const double> d) {
    if (!d.empty())  // an empty map is zero, as frame_backward reads it
      for (std::size_t i = 0; i < n; ++i) sum[i] += scale * d[i];
  };
  add(b.pending.L, dL);
  add(b.pending.a, da);
  add(b.pending.b, db);
}

const DescriptorPass& frame_descriptors(GuidanceBuffers& b) {
  if (b.descriptors_frame != b.frame_builds) {
    b.descriptors_frame = 0;
    descriptors_forward(b.frame.lab, b.descriptors);
    b.descriptors_frame = b.frame_builds;
  }
  return b.descriptors;
}

}  // namespace detail

}  // namespace sfrida::planner
