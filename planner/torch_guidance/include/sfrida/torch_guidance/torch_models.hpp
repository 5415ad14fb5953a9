#pragma once
/// TorchScript plug-ins behind the guidance interfaces: a learned image
/// encoder (ImageEncoder), an ArtEmis emotion classifier (ImageEmotionModel)
/// and an audio encoder (AudioEncoder), each loaded from `M.pt` and its
/// sidecar `M.json` (docs/plugins.md). The gradient of a planner loss runs
/// through libtorch's autograd: the painting becomes a tensor, is resized and
/// normalised in torch, goes through the model, and the gradient image comes
/// back into the renderer's backward pass. This header includes no libtorch
/// header; only src/torch_models.cpp does (libtorch headers are slow to compile).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sfrida/guidance/emotion_model.hpp"
#include "sfrida/guidance/sound_encoder.hpp"
#include "sfrida/torch_guidance/image_augmentation.hpp"
#include "sfrida/torch_guidance/model_sidecar.hpp"

namespace sfrida::planner {

namespace detail {
struct TorchModel;  // the loaded module, its sidecar and its dtype (torch_models.cpp)
}

/// Makes libtorch deterministic for this process: one intra-op and one
/// inter-op thread, deterministic algorithms, no JIT graph optimisation
/// (fusion would change the numerics between the first runs and later ones).
/// Every load calls it; it is idempotent.
void make_torch_deterministic();

/// Image -> embedding, differentiable. Input: 1x3xHxW (H, W from the
/// sidecar), float32 or float64 as the model's parameters are; output 1xD.
/// With augmentations (N views), encode_backward scores a batch of N warped
/// views (N x 3 x H x W -> N x D; image_augmentation.hpp), while encode()
/// sees the image as it is.
class TorchImageEncoder final : public ImageEncoder {
 public:
  /// Loads and checks `model` (a probe forward on a grey image checks the
  /// input and output shapes and that the outputs are finite; with
  /// augmentations, a batch of N views too). Throws InputError naming the
  /// file and what is wrong.
  explicit TorchImageEncoder(const std::filesystem::path& model, const ImageAugmentation& augmentation = {});
  std::vector<std::string> axes() const override;
  std::vector<double> encode(const Image& image) const override;
  /// (libtorch keeps its own buffers: `workspace` is not used.)
  std::vector<double> encode_backward(const Image& image, const EmbeddingLossGrad& loss_grad, double scale,
                                      std::span<double> grad_image, GuidanceWorkspace& workspace) const override;
  int loss_views() const override;
  const ModelSidecar& sidecar() const;
  const ImageAugmentation& augmentation() const { return augmentation_; }

 private:
  std::shared_ptr<detail::TorchModel> model_;
  ImageAugmentation augmentation_;
};

/// Image -> 9 ArtEmis logits; the scores are their softmax (computed in torch).
class TorchEmotionModel final : public ImageEmotionModel {
 public:
  explicit TorchEmotionModel(const std::filesystem::path& model);
  EmotionVector predict(const Image& image) const override;
  /// (libtorch keeps its own buffers: `workspace` is not used.)
  EmotionVector predict_backward(const Image& image, const EmbeddingLossGrad& loss_grad, double scale,
                                 std::span<double> grad_image, GuidanceWorkspace& workspace) const override;
  const ModelSidecar& sidecar() const;

 private:
  std::shared_ptr<detail::TorchModel> model_;
};

/// Log-mel spectrogram (1 x n_mels x frames, log_mel.hpp) -> embedding 1xD;
/// forward only.
class TorchAudioEncoder final : public AudioEncoder {
 public:
  explicit TorchAudioEncoder(const std::filesystem::path& model);
  std::vector<std::string> axes() const override;
  std::vector<double> encode(const AudioClip& clip) const override;
  const ModelSidecar& sidecar() const;

 private:
  std::shared_ptr<detail::TorchModel> model_;
};

}  // namespace sfrida::planner
