#pragma once
/// The guidance workspace (docs/guidance.md#the-guidance-workspace): the
/// memory an evaluation of the guidance computations writes besides its
/// result, kept by the caller between evaluations as KinematicsData is
/// kept beside a RobotModel. The guidance terms and encoders hold no mutable
/// state: each evaluation gets a workspace, one per thread that evaluates.
#include <memory>

#include "sfrida/objective/objective.hpp"

namespace sfrida::planner {

namespace detail {
struct GuidanceBuffers;  // guidance/src/guidance_buffers.hpp
}

/// The analysis frame of the painting being evaluated, the forward passes
/// that the backward passes read (descriptors, style pyramid, sketch
/// edges) and the gradient maps on the frame. Every guidance term's
/// make_workspace() makes one, and the guidance terms of one objective
/// share one: the frame (keyed by the painting's bytes) and the descriptors
/// (keyed by the frame) are built once per painting whichever term asks
/// first. The encoders and emotion models take one. Its contents before a
/// call never change the call's result.
class GuidanceWorkspace final : public TermWorkspace {
 public:
  bool shareable() const override { return true; }
  GuidanceWorkspace();
  ~GuidanceWorkspace() override;
  GuidanceWorkspace(GuidanceWorkspace&&) noexcept;
  GuidanceWorkspace& operator=(GuidanceWorkspace&&) noexcept;

  /// On: the terms add their d(loss)/d(L*, a*, b*) of the analysis frame into
  /// one sum, spread over the painting's pixels once, by finish().
  void set_deferred_gradients(bool on) override;
  void finish(std::span<double> grad_image) override;
  /// Within an evaluation the terms share one analysis frame, built by the
  /// first of them, without comparing the painting's pixels.
  void begin_evaluation(const Image& painting) override;

  /// For the guidance sources: the buffers themselves.
  detail::GuidanceBuffers& buffers() { return *buffers_; }

 private:
  std::unique_ptr<detail::GuidanceBuffers> buffers_;
};

}  // namespace sfrida::planner
