#pragma once
/// Emotions: the nine ArtEmis categories, the image-to-emotion model E_img
/// (color-emotion relations, differentiable), the pleasure-arousal-dominance
/// (PAD) to emotion mapping shared with the speech model, the direct emotion
/// inputs, and the paper's Table 1 of speech-emotion dataset labels.
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "sfrida/guidance/embedding.hpp"
#include "sfrida/guidance/guidance_workspace.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/guidance/image_descriptors.hpp"

namespace sfrida::planner {

inline constexpr int kEmotionCount = 9;
/// Scores (or weights) of amusement, awe, contentment, excitement, anger,
/// disgust, fear, sadness, something else (ArtEmis's order;
/// docs/guidance.md#the-nine-emotions-and-their-order).
using EmotionVector = std::array<double, kEmotionCount>;

/// The nine names in order ("something else" has a space).
std::span<const std::string_view, kEmotionCount> emotion_names();
/// Index of a name (case-insensitive; "something_else" and "something-else" accepted).
std::optional<int> emotion_index(std::string_view name);
/// `--emotion NAME` -> one-hot; throws InputError("--emotion", "", ...) naming the valid ones.
EmotionVector parse_emotion_name(std::string_view name);
/// `--emotion-weights w1,...,w9`: nine numbers >= 0, not all zero; throws InputError.
EmotionVector parse_emotion_weights(std::string_view text);

/// Pleasure, arousal, dominance, each about [-1, 1].
struct Pad {
  double pleasure{}, arousal{}, dominance{};
};

/// The PAD prototype of each emotion: pleasure and arousal from its direction
/// on Russell's (1980) circumplex, dominance from Mehrabian's values where
/// published (docs/guidance.md lists them).
Pad emotion_prototype(int emotion);
/// Scores (summing to 1) from a PAD point: softmax of -|pad - prototype|^2 / (2 s^2)
/// plus half the log ArtEmis label share, beside a reject class whose share is
/// spread evenly over the nine; then times exp(`extra_logits`), renormalised.
EmotionVector emotions_from_pad(const Pad& pad, const EmotionVector& extra_logits = {});
/// Index of the largest entry.
int top_emotion(const EmotionVector& e);

/// Image-to-emotion E_img: a learned ArtEmis classifier would implement this.
class ImageEmotionModel {
 public:
  virtual ~ImageEmotionModel() = default;
  virtual EmotionVector predict(const Image& image) const = 0;
  /// Predicts, asks `loss_grad` for d(loss)/d(scores), adds `scale` *
  /// d(loss)/d(image), working in `workspace` (the caller's, reused between calls).
  virtual EmotionVector predict_backward(const Image& image, const EmbeddingLossGrad& loss_grad, double scale,
                                         std::span<double> grad_image, GuidanceWorkspace& workspace) const = 0;
};

/// The analytic E_img: Valdez & Mehrabian (1994) pleasure and arousal from
/// standardised brightness and saturation against each emotion's place on
/// Russell's (1980) circumplex; the arousal the strokes convey (contrast,
/// edge density, broken and oblique strokes) against the same place; hue
/// associations as extra logits.
class ColorEmotionModel final : public ImageEmotionModel {
 public:
  EmotionVector predict(const Image& image) const override;
  EmotionVector predict_backward(const Image& image, const EmbeddingLossGrad& loss_grad, double scale,
                                 std::span<double> grad_image, GuidanceWorkspace& workspace) const override;
  static EmotionVector from_descriptors(const ImageDescriptors& d);
  /// Scores from descriptors; asks `loss_grad` for d(loss)/d(scores) and adds
  /// d(loss)/d(descriptors) into `d_descriptors` (lets terms that share the
  /// descriptors run one backward pass over the pixels).
  static EmotionVector descriptor_backward(const ImageDescriptors& d, const EmbeddingLossGrad& loss_grad,
                                           std::array<double, kDescriptorCount>& d_descriptors);
  /// The regression to a target's place on the circumplex: `weight` times the
  /// target-weighted mean over its emotions k of
  /// ((P - P_k)^2 + (A - A_k)^2) / (2 * 0.25^2) + (K - A_k)^2 / (2 * 0.45^2),
  /// smallest at the place (docs/guidance.md#emotion, "the place term"); adds
  /// its gradient into `d_descriptors`, returns it (0 for weight 0).
  static double place_backward(const ImageDescriptors& d, const EmotionVector& target, double weight,
                               std::array<double, kDescriptorCount>& d_descriptors);
  /// predict_backward plus the place term of `target` (weight `place_weight`,
  /// added into `loss`), in one pass over the pixels.
  EmotionVector predict_backward_to_place(const Image& image, const EmbeddingLossGrad& loss_grad,
                                          const EmotionVector& target, double place_weight, double& loss,
                                          double scale, std::span<double> grad_image,
                                          GuidanceWorkspace& workspace) const;
  /// Valdez & Mehrabian's PAD from the painting's brightness and saturation (colour only).
  static Pad pad_from_descriptors(const ImageDescriptors& d);
  /// The arousal the strokes convey, about [-1, 1]: contrast, edge density,
  /// broken crossing strokes, oblique against horizontal lines.
  static double stroke_arousal(const ImageDescriptors& d);
};

/// One row of the paper's Table 1: a dataset's label and its ArtEmis emotion.
struct SpeechEmotionLabel {
  std::string_view dataset;  ///< RAVDESS, CREMA-D, TESS, SAVEE or IEMOCAP
  std::string_view label;    ///< as the dataset spells it
  int emotion;               ///< ArtEmis index
};
/// Every row of Table 1.
std::span<const SpeechEmotionLabel> speech_emotion_labels();
/// The ArtEmis emotion of a dataset label (dataset and label case-insensitive).
std::optional<int> artemis_emotion_of(std::string_view dataset, std::string_view label);

}  // namespace sfrida::planner
