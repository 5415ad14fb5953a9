#pragma once
/// The natural-sound guidance encoders: Audio(a) and Image(p) into one shared
/// space whose named axes come from published audio-visual cross-modal
/// correspondences (docs/guidance.md gives the sources and equations).
/// Each axis is in [-1, 1]; 0 is "neither". A learned pair (e.g. CLIP and an
/// audio CLIP) would implement the same two interfaces.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sfrida/guidance/audio_clip.hpp"
#include "sfrida/guidance/audio_features.hpp"
#include "sfrida/guidance/embedding.hpp"
#include "sfrida/guidance/guidance_workspace.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/guidance/image_descriptors.hpp"

namespace sfrida::planner {

/// Axes of the built-in shared space, in vector order:
/// lightness, saturation, contrast, size, texture, energy, yellowness,
/// continuity, horizontality.
std::span<const std::string_view> shared_axis_names();
inline constexpr int kSharedAxes = 9;

/// Audio side of a shared audio-visual space.
class AudioEncoder {
 public:
  virtual ~AudioEncoder() = default;
  virtual std::vector<std::string> axes() const = 0;
  virtual std::vector<double> encode(const AudioClip& clip) const = 0;
};

/// Image side of a shared space; differentiable.
class ImageEncoder {
 public:
  virtual ~ImageEncoder() = default;
  virtual std::vector<std::string> axes() const = 0;
  virtual std::vector<double> encode(const Image& image) const = 0;
  /// Encodes `image`, asks `loss_grad` for d(loss)/d(encoding) and adds
  /// `scale` * d(loss)/d(image) into `grad_image`, working in `workspace`
  /// (the caller's, reused between calls). Returns the encoding.
  /// An encoder with augmentations scores several views of the image
  /// (docs/plugins.md#augmentations): it calls `loss_grad` once per view and
  /// adds the mean of their gradients, and returns the mean encoding.
  virtual std::vector<double> encode_backward(const Image& image, const EmbeddingLossGrad& loss_grad, double scale,
                                              std::span<double> grad_image, GuidanceWorkspace& workspace) const = 0;
  /// How many times encode_backward calls `loss_grad`: a term's loss is the
  /// mean of those calls' losses. 1 but for an encoder with augmentations.
  virtual int loss_views() const { return 1; }
};

/// The analytic audio encoder: features -> cross-modal axes.
class CrossModalAudioEncoder final : public AudioEncoder {
 public:
  std::vector<std::string> axes() const override;
  std::vector<double> encode(const AudioClip& clip) const override;
  /// The axes from already extracted features.
  static std::vector<double> encode_features(const AudioFeatures& features);
};

/// The analytic image encoder: differentiable descriptors -> the same axes.
class CrossModalImageEncoder final : public ImageEncoder {
 public:
  std::vector<std::string> axes() const override;
  std::vector<double> encode(const Image& image) const override;
  std::vector<double> encode_backward(const Image& image, const EmbeddingLossGrad& loss_grad, double scale,
                                      std::span<double> grad_image, GuidanceWorkspace& workspace) const override;
  /// The axes from descriptors.
  static std::vector<double> encode_descriptors(const ImageDescriptors& descriptors);
};

}  // namespace sfrida::planner
