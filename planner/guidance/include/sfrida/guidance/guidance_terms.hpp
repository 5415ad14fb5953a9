#pragma once
/// The S-FRIDA objective terms: natural sound (L_NS), speech (L_S = text +
/// tone emotion), emotion, text. Sketch and style are in sketch_term.hpp and
/// style_term.hpp. Each is an ObjectiveTerm, so the optimizer sums them as
/// w_a L_{NS|S} + sum w_i l_i.
#include <memory>
#include <string>
#include <vector>

#include "sfrida/guidance/emotion_model.hpp"
#include "sfrida/objective/objective.hpp"
#include "sfrida/guidance/sound_encoder.hpp"
#include "sfrida/guidance/text_lexicon.hpp"

namespace sfrida::planner {

/// L_NS = 1 - cos(Image(p), f_a) ("audio").
class SoundTerm final : public ObjectiveTerm {
 public:
  SoundTerm(std::vector<double> audio_embedding, std::shared_ptr<const ImageEncoder> encoder);
  std::string name() const override { return "audio"; }
  /// A GuidanceWorkspace.
  std::unique_ptr<TermWorkspace> make_workspace() const override;
  double image_loss(const Image& painting, double scale, std::span<double> grad_image,
                    TermWorkspace* workspace) const override;
  const std::vector<double>& target() const { return target_; }

 private:
  std::vector<double> target_;
  std::shared_ptr<const ImageEncoder> encoder_;
};

/// 1 - cos(E(p), target) under a term name of the caller's choosing: a text
/// embedding against a learned image encoder ("text_embedding";
/// docs/plugins.md#what-each-plug-in-drives).
class EmbeddingTerm final : public ObjectiveTerm {
 public:
  EmbeddingTerm(std::string name, std::vector<double> target, std::shared_ptr<const ImageEncoder> encoder);
  std::string name() const override { return name_; }
  /// A GuidanceWorkspace.
  std::unique_ptr<TermWorkspace> make_workspace() const override;
  double image_loss(const Image& painting, double scale, std::span<double> grad_image,
                    TermWorkspace* workspace) const override;

 private:
  std::string name_;
  std::vector<double> target_;
  std::shared_ptr<const ImageEncoder> encoder_;
};

/// Weight of the place term of a direct emotion input (docs/guidance.md#emotion;
/// chosen in docs/guidance.md#the-emotion-survey).
inline constexpr double kEmotionPlaceWeight = 0.2;

/// 1 - cos(e_target, E_img(p)) ("emotion"), plus, with the built-in
/// ColorEmotionModel, `place_weight` times its regression to the target's
/// place on the circumplex (ColorEmotionModel::place_backward).
class EmotionTerm final : public ObjectiveTerm {
 public:
  EmotionTerm(const EmotionVector& target, std::shared_ptr<const ImageEmotionModel> model,
              double place_weight = kEmotionPlaceWeight);
  std::string name() const override { return "emotion"; }
  /// A GuidanceWorkspace.
  std::unique_ptr<TermWorkspace> make_workspace() const override;
  double image_loss(const Image& painting, double scale, std::span<double> grad_image,
                    TermWorkspace* workspace) const override;

 private:
  EmotionVector target_;
  std::shared_ptr<const ImageEmotionModel> model_;
  double place_weight_;
};

/// Color-goal loss of a text: mean over goals of (1 - p_k), p_k the share of
/// the goal's region whose color lies near the goal color (Gaussian in
/// CIELAB, sigma 20); adds `scale` * gradient. 0 when there are no goals.
double color_goal_loss(const std::vector<ColorGoal>& goals, const Image& painting, double scale,
                        std::span<double> grad_image);

/// Text guidance ("text"): color goals, plus the emotion loss of its mood words.
class TextTerm final : public ObjectiveTerm {
 public:
  TextTerm(TextMeaning meaning, std::shared_ptr<const ImageEmotionModel> model);
  std::string name() const override { return "text"; }
  /// A GuidanceWorkspace.
  std::unique_ptr<TermWorkspace> make_workspace() const override;
  double image_loss(const Image& painting, double scale, std::span<double> grad_image,
                    TermWorkspace* workspace) const override;
  const TextMeaning& meaning() const { return meaning_; }

 private:
  TextMeaning meaning_;
  std::shared_ptr<const ImageEmotionModel> model_;
};

/// L_S = text loss of the transcript + emotion loss of the tone ("speech").
class SpeechTerm final : public ObjectiveTerm {
 public:
  SpeechTerm(std::string transcript, const EmotionVector& tone, std::shared_ptr<const ImageEmotionModel> model);
  std::string name() const override { return "speech"; }
  /// A GuidanceWorkspace.
  std::unique_ptr<TermWorkspace> make_workspace() const override;
  double image_loss(const Image& painting, double scale, std::span<double> grad_image,
                    TermWorkspace* workspace) const override;
  const std::string& transcript() const { return transcript_; }
  const EmotionVector& tone() const { return tone_; }

 private:
  std::string transcript_;
  TextMeaning meaning_;
  EmotionVector tone_;
  std::shared_ptr<const ImageEmotionModel> model_;
};

}  // namespace sfrida::planner
