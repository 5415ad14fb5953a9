#include "sfrida/guidance/guidance_terms.hpp"

#include <cmath>

#include "guidance_buffers.hpp"
#include "sfrida/core/color.hpp"
#include "sfrida/core/cpu_features.hpp"
#include "sfrida/core/exp_reproducible.hpp"
#include "sfrida/guidance/lab_image.hpp"

namespace sfrida::planner {
namespace {

constexpr double kColorSigma = 20.0;   // CIELAB units: "near" a goal color
constexpr double kRegionSoftness = 0.08; // of the height: soft top/bottom split

double region_weight(Region r, int v, int h) {
  if (r == Region::anywhere) return 1.0;
  const double top = 1.0 / (1.0 + std::exp(-((0.5 * h) - (v + 0.5)) / (kRegionSoftness * h)));
  return r == Region::top ? top : 1.0 - top;
}

double emotion_loss(const ImageEmotionModel& model, const EmotionVector& target, const Image& painting, double scale,
                    std::span<double> grad_image, GuidanceWorkspace& workspace) {
  double loss = 0.0;
  model.predict_backward(painting, cosine_loss_grad(target, loss), scale, grad_image, workspace);
  return loss;
}

std::unique_ptr<TermWorkspace> guidance_workspace() { return std::make_unique<GuidanceWorkspace>(); }

}  // namespace

SoundTerm::SoundTerm(std::vector<double> audio_embedding, std::shared_ptr<const ImageEncoder> encoder)
    : target_(std::move(audio_embedding)), encoder_(std::move(encoder)) {}

std::unique_ptr<TermWorkspace> SoundTerm::make_workspace() const { return guidance_workspace(); }

double SoundTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image,
                             TermWorkspace* workspace) const {
  double loss = 0.0;
  encoder_->encode_backward(painting, cosine_loss_grad(target_, loss), scale, grad_image,
                            workspace_as<GuidanceWorkspace>(workspace, "audio"));
  return loss / encoder_->loss_views();  // the mean over the encoder's views (1 without augmentations)
}

EmbeddingTerm::EmbeddingTerm(std::string name, std::vector<double> target, std::shared_ptr<const ImageEncoder> encoder)
    : name_(std::move(name)), target_(std::move(target)), encoder_(std::move(encoder)) {}

std::unique_ptr<TermWorkspace> EmbeddingTerm::make_workspace() const { return guidance_workspace(); }

double EmbeddingTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image,
                                 TermWorkspace* workspace) const {
  double loss = 0.0;
  encoder_->encode_backward(painting, cosine_loss_grad(target_, loss), scale, grad_image,
                            workspace_as<GuidanceWorkspace>(workspace, name_));
  return loss / encoder_->loss_views();
}

EmotionTerm::EmotionTerm(const EmotionVector& target, std::shared_ptr<const ImageEmotionModel> model,
                         double place_weight)
    : target_(target), model_(std::move(model)), place_weight_(place_weight) {}

std::unique_ptr<TermWorkspace> EmotionTerm::make_workspace() const { return guidance_workspace(); }

double EmotionTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image,
                               TermWorkspace* workspace) const {
  GuidanceWorkspace& ws = workspace_as<GuidanceWorkspace>(workspace, "emotion");
  // The place term needs the built-in model's pleasure, arousal and stroke
  // arousal; another model (a learned classifier) has only its scores.
  const auto* color_model = dynamic_cast<const ColorEmotionModel*>(model_.get());
  if (!color_model || place_weight_ == 0.0) return emotion_loss(*model_, target_, painting, scale, grad_image, ws);
  double loss = 0.0;
  color_model->predict_backward_to_place(painting, cosine_loss_grad(target_, loss), target_, place_weight_, loss, scale,
                                         grad_image, ws);
  return loss;
}

namespace {

/// One frame row of w pixels against the color goal c: nearness m =
/// exp(-d^2 / (2 s^2)) into `near`, and k m (x - c) added into the gradient maps.
// A loop without a running sum (the row's share is summed afterwards, in
// column order) and with the exp in plain arithmetic, so that it
// vectorises; compiled twice, plain and AVX2, the same operations per
// column either way.
[[gnu::always_inline]] inline void goal_row_body(const double* __restrict L, const double* __restrict A,
                                                 const double* __restrict B, double* __restrict gL,
                                                 double* __restrict gA, double* __restrict gB,
                                                 double* __restrict near, int w, double cL, double ca, double cb,
                                                 double inv_2s2, double kw) {
  for (int u = 0; u < w; ++u) {
    const double dl = L[u] - cL, dA = A[u] - ca, dB = B[u] - cb;
    const double m = sfrida::detail::exp_reproducible(-(dl * dl + dA * dA + dB * dB) * inv_2s2);
    near[u] = m;
    const double k = kw * m;
    gL[u] += k * dl;
    gA[u] += k * dA;
    gB[u] += k * dB;
  }
}

void goal_row_plain(const double* L, const double* A, const double* B, double* gL, double* gA, double* gB,
                    double* near, int w, double cL, double ca, double cb, double inv_2s2, double kw) {
  goal_row_body(L, A, B, gL, gA, gB, near, w, cL, ca, cb, inv_2s2, kw);
}
[[gnu::target("avx2")]] void goal_row_avx2(const double* L, const double* A, const double* B, double* gL, double* gA,
                                           double* gB, double* near, int w, double cL, double ca, double cb,
                                           double inv_2s2, double kw) {
  goal_row_body(L, A, B, gL, gA, gB, near, w, cL, ca, cb, inv_2s2, kw);
}

// The color-goal loss on the frame's Lab maps; adds its gradient into
// `grad` (the frame's size); `row_w` and `near` are scratch.
double color_goals_on(const std::vector<ColorGoal>& goals, const LabImage& lab, detail::LabMaps& grad,
                      std::vector<double>& row_w, std::vector<double>& near) {
  if (goals.empty()) return 0.0;
  const int w = lab.width, h = lab.height;
  const double per_goal = 1.0 / static_cast<double>(goals.size());
  double loss = 0.0;
  const double inv_2s2 = 1.0 / (2.0 * kColorSigma * kColorSigma);
  double *dL = grad.L.data(), *da = grad.a.data(), *db = grad.b.data();
  row_w.resize(static_cast<std::size_t>(h));
  for (const auto& goal : goals) {
    const Lab c = rgb_to_lab(goal.color);
    // The region weight depends on the row only.
    double wsum = 0.0;
    for (int v = 0; v < h; ++v) wsum += w * (row_w[static_cast<std::size_t>(v)] = region_weight(goal.region, v, h));
    double share = 0.0;
    near.resize(static_cast<std::size_t>(w));
    for (int v = 0; v < h; ++v) {
      const double wt = row_w[static_cast<std::size_t>(v)];
      // d(1 - share/wsum)/dLab = -(w/wsum) m * (-(x - c) / s^2)
      const double kw = per_goal * wt / wsum * 2.0 * inv_2s2;
      const std::size_t row = static_cast<std::size_t>(v) * w;
      auto* run = cpu_has_avx2() ? &goal_row_avx2 : &goal_row_plain;
      run(lab.L.data() + row, lab.a.data() + row, lab.b.data() + row, dL + row, da + row, db + row, near.data(), w,
          c.L, c.a, c.b, inv_2s2, kw);
      double row_share = 0.0;
      for (int u = 0; u < w; ++u) row_share += near[static_cast<std::size_t>(u)];
      share += wt * row_share;
    }
    loss += per_goal * (1.0 - share / wsum);
  }
  return loss;
}

// Text meaning (color goals, mood) and an optional tone, in one backward
// pass over the pixels when the emotion model is the built-in one.
double text_and_tone_loss(const TextMeaning& meaning, const EmotionVector* tone, const ImageEmotionModel& model,
                          const Image& painting, double scale, std::span<double> grad_image,
                          GuidanceWorkspace& workspace) {
  // Shares of color and the emotion descriptors are global statistics: read on the analysis frame.
  detail::GuidanceBuffers& b = workspace.buffers();
  const LabImage& lab = detail::analysis_frame(painting, b).lab;
  const std::size_t n = lab.pixels();
  b.lab_grad.zeroed(n);
  double loss = color_goals_on(meaning.colors, lab, b.lab_grad, b.row_weights, b.goal_nearness);
  std::vector<const EmotionVector*> targets;
  if (meaning.has_emotion) targets.push_back(&meaning.emotion);
  if (tone) targets.push_back(tone);
  const auto* color_model = dynamic_cast<const ColorEmotionModel*>(&model);
  if (color_model && !targets.empty()) {
    std::array<double, kDescriptorCount> ddesc{};
    detail::frame_descriptors(b);
    for (const EmotionVector* t : targets)
      ColorEmotionModel::descriptor_backward(b.descriptors.d, cosine_loss_grad(*t, loss), ddesc);
    detail::LabMaps& e = b.descriptor_grad;
    e.sized(n);  // written in full
    detail::descriptors_lab_gradient(lab, b.descriptors, ddesc, e.L, e.a, e.b);
    for (std::size_t i = 0; i < n; ++i) {
      b.lab_grad.L[i] += e.L[i];
      b.lab_grad.a[i] += e.a[i];
      b.lab_grad.b[i] += e.b[i];
    }
    targets.clear();
  }
  if (scale != 0.0)
    detail::spread_frame_gradient(b, b.lab_grad.L, b.lab_grad.a, b.lab_grad.b, scale, grad_image);
  // Another emotion model: through its own interface.
  for (const EmotionVector* t : targets) loss += emotion_loss(model, *t, painting, scale, grad_image, workspace);
  return loss;
}

}  // namespace

double color_goal_loss(const std::vector<ColorGoal>& goals, const Image& painting, double scale,
                       std::span<double> grad_image) {
  if (goals.empty()) return 0.0;
  GuidanceWorkspace workspace;
  detail::GuidanceBuffers& b = workspace.buffers();
  const LabImage& lab = detail::analysis_frame(painting, b).lab;
  b.lab_grad.zeroed(lab.pixels());
  const double loss = color_goals_on(goals, lab, b.lab_grad, b.row_weights, b.goal_nearness);
  if (scale != 0.0)
    detail::spread_frame_gradient(b, b.lab_grad.L, b.lab_grad.a, b.lab_grad.b, scale, grad_image);
  return loss;
}

TextTerm::TextTerm(TextMeaning meaning, std::shared_ptr<const ImageEmotionModel> model)
    : meaning_(std::move(meaning)), model_(std::move(model)) {}

std::unique_ptr<TermWorkspace> TextTerm::make_workspace() const { return guidance_workspace(); }

double TextTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image,
                            TermWorkspace* workspace) const {
  return text_and_tone_loss(meaning_, nullptr, *model_, painting, scale, grad_image,
                            workspace_as<GuidanceWorkspace>(workspace, "text"));
}

SpeechTerm::SpeechTerm(std::string transcript, const EmotionVector& tone, std::shared_ptr<const ImageEmotionModel> model)
    : transcript_(std::move(transcript)), meaning_(interpret_text(transcript_)), tone_(tone), model_(std::move(model)) {}

std::unique_ptr<TermWorkspace> SpeechTerm::make_workspace() const { return guidance_workspace(); }

double SpeechTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image,
                              TermWorkspace* workspace) const {
  return text_and_tone_loss(meaning_, &tone_, *model_, painting, scale, grad_image,
                            workspace_as<GuidanceWorkspace>(workspace, "speech"));
}

}  // namespace sfrida::planner
