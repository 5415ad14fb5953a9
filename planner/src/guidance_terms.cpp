#include "sfrida/planner/guidance_terms.hpp"

#include <cmath>

#include "sfrida/planner/lab_image.hpp"

namespace sfrida {
namespace {

constexpr double kColourSigma = 20.0;   // CIELAB units: "near" a goal colour
constexpr double kRegionSoftness = 0.08; // of the height: soft top/bottom split

double region_weight(Region r, int v, int h) {
  if (r == Region::anywhere) return 1.0;
  const double top = 1.0 / (1.0 + std::exp(-((0.5 * h) - (v + 0.5)) / (kRegionSoftness * h)));
  return r == Region::top ? top : 1.0 - top;
}

double emotion_loss(const ImageEmotionModel& model, const EmotionVector& target, const Image& painting, double scale,
                    std::span<double> grad_image) {
  double loss = 0.0;
  model.predict_backward(
      painting,
      [&](const std::vector<double>& e) {
        std::vector<double> g;
        loss = cosine_loss(e, target, &g);
        return g;
      },
      scale, grad_image);
  return loss;
}

}  // namespace

SoundTerm::SoundTerm(std::vector<double> audio_embedding, std::shared_ptr<const ImageEncoder> encoder)
    : target_(std::move(audio_embedding)), encoder_(std::move(encoder)) {}

double SoundTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image) const {
  double loss = 0.0;
  encoder_->encode_backward(
      painting,
      [&](const std::vector<double>& f) {
        std::vector<double> g;
        loss = cosine_loss(f, target_, &g);
        return g;
      },
      scale, grad_image);
  return loss;
}

EmotionTerm::EmotionTerm(const EmotionVector& target, std::shared_ptr<const ImageEmotionModel> model)
    : target_(target), model_(std::move(model)) {}

double EmotionTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image) const {
  return emotion_loss(*model_, target_, painting, scale, grad_image);
}

double colour_goal_loss(const std::vector<ColourGoal>& goals, const Image& painting, double scale,
                        std::span<double> grad_image) {
  if (goals.empty()) return 0.0;
  const auto lab_ptr = to_lab_image_shared(painting);
  const LabImage& lab = *lab_ptr;
  const std::size_t n = lab.pixels();
  std::vector<double> dL(n, 0.0), da(n, 0.0), db(n, 0.0);
  const double per_goal = 1.0 / static_cast<double>(goals.size());
  double loss = 0.0;
  const double inv_2s2 = 1.0 / (2.0 * kColourSigma * kColourSigma);
  for (const auto& goal : goals) {
    const Lab c = rgb_to_lab(goal.colour);
    double wsum = 0.0, share = 0.0;
    std::vector<double> wts(n);
    for (std::size_t i = 0; i < n; ++i) {
      const int v = static_cast<int>(i / static_cast<std::size_t>(lab.width));
      wts[i] = region_weight(goal.region, v, lab.height);
      wsum += wts[i];
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double dl = lab.L[i] - c.L, dA = lab.a[i] - c.a, dB = lab.b[i] - c.b;
      const double m = std::exp(-(dl * dl + dA * dA + dB * dB) * inv_2s2);
      share += wts[i] * m;
      // d(1 - share/wsum)/dLab = -(w/wsum) m * (-(x - c) / s^2)
      const double k = per_goal * wts[i] / wsum * m * 2.0 * inv_2s2;
      dL[i] += k * dl;
      da[i] += k * dA;
      db[i] += k * dB;
    }
    loss += per_goal * (1.0 - share / wsum);
  }
  lab_backward(lab, dL, da, db, scale, grad_image);
  return loss;
}

TextTerm::TextTerm(TextMeaning meaning, std::shared_ptr<const ImageEmotionModel> model)
    : meaning_(std::move(meaning)), model_(std::move(model)) {}

double TextTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image) const {
  double loss = colour_goal_loss(meaning_.colours, painting, scale, grad_image);
  if (meaning_.has_emotion) loss += emotion_loss(*model_, meaning_.emotion, painting, scale, grad_image);
  return loss;
}

SpeechTerm::SpeechTerm(std::string transcript, const EmotionVector& tone, std::shared_ptr<const ImageEmotionModel> model)
    : transcript_(std::move(transcript)), meaning_(interpret_text(transcript_)), tone_(tone), model_(std::move(model)) {}

double SpeechTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image) const {
  double loss = colour_goal_loss(meaning_.colours, painting, scale, grad_image);
  if (meaning_.has_emotion) loss += emotion_loss(*model_, meaning_.emotion, painting, scale, grad_image);
  return loss + emotion_loss(*model_, tone_, painting, scale, grad_image);
}

}  // namespace sfrida
