#include "sfrida/guidance/sound_encoder.hpp"

#include <array>
#include <cmath>

#include "guidance_autodiff.hpp"
#include "guidance_buffers.hpp"

namespace sfrida::planner {
namespace {

constexpr std::array<std::string_view, kSharedAxes> kAxes = {"lightness", "saturation", "contrast",   "size",
                                                             "texture",   "energy",     "yellowness", "continuity",
                                                             "horizontality"};

// Typical orientation coherence and horizontality of a painting (within the
// 0.55-0.77 coherence of the planning test's paintings; no preferred
// direction; docs/guidance.md, "Normalisation").
constexpr double kTypicalCoherence = 0.6;
constexpr double kTypicalHorizontality = 0.0;

// The image head, templated so that doubles and forward-mode duals share it.
// Each axis is tanh of a z-score: (descriptor - typical) / spread; the
// typical values are those of a planned painting on white (lightness) and of
// a mid-grey, mildly colored, moderately busy painting (docs/guidance.md, "Normalisation").
template <class T>
std::array<T, kSharedAxes> image_head(const std::array<T, kDescriptorCount>& d) {
  using std::tanh;
  const auto at = [&](Descriptor x) -> const T& { return d[static_cast<int>(x)]; };
  return {
      tanh((at(Descriptor::mean_lightness) - 68.0) / 12.0),   // pitch/brightness <-> lightness (a 120-stroke plan: L* 60-80)
      tanh((at(Descriptor::mean_chroma) - 20.0) / 12.0),      // loudness, brightness <-> saturation
      tanh((at(Descriptor::lightness_std) - 20.0) / 10.0),    // loudness, attack <-> contrast
      tanh((at(Descriptor::coarse_contrast) - 15.0) / 8.0),   // loudness, low pitch <-> size of shapes
      tanh((at(Descriptor::edge_density) - 2.5) / 1.5),       // noisiness, roughness <-> texture, edge density
      tanh((at(Descriptor::diagonality) - 0.4) / 0.15),       // onset rate, attack <-> dynamic (oblique) strokes
      tanh(at(Descriptor::mean_b) / 15.0),                    // pitch/brightness <-> yellow vs blue
      tanh((at(Descriptor::coherence) - kTypicalCoherence) / 0.1),        // sustained, tonal <-> long smooth strokes
      tanh((at(Descriptor::horizontality) - kTypicalHorizontality) / 0.15),  // steady <-> horizontal, percussive <-> vertical
  };
}

}  // namespace

std::span<const std::string_view> shared_axis_names() { return kAxes; }

std::vector<std::string> CrossModalAudioEncoder::axes() const { return {kAxes.begin(), kAxes.end()}; }
std::vector<std::string> CrossModalImageEncoder::axes() const { return {kAxes.begin(), kAxes.end()}; }

std::vector<double> CrossModalAudioEncoder::encode(const AudioClip& clip) const {
  return encode_features(extract_audio_features(clip));
}

std::vector<double> CrossModalAudioEncoder::encode_features(const AudioFeatures& f) {
  // Each cue as a z-score about the median of the design split of the
  // varied sound set, over about its spread (docs/guidance.md, "Normalisation").
  // Brightness: spectral centroid in octaves; for tonal sounds the pitch
  // counts half (pitch and brightness both map to lightness).
  double bright = (std::log2(std::max(f.centroid_hz, 20.0) / 1000.0) + 0.5) / 2.5;
  if (f.voiced_fraction > 0.5 && f.pitch_hz > 0.0)
    bright = 0.5 * bright + 0.5 * std::log2(f.pitch_hz / 250.0) / 2.5;
  const double loud = (f.loudness_db + 21.0) / 10.0;
  const double attack = (f.attack_db - 12.0) / 12.0;
  const double noisy = (std::log10(std::max(f.flatness, 1e-6)) + 2.1) / 1.6;
  const double rough = (f.fluctuation_db - 1.4) / 0.9;
  const double rate = (std::log2(f.onset_rate + 0.25) - 1.6) / 1.8;
  const double yellow = std::log2(std::max(f.rolloff_hz, 20.0) / 1000.0) / 2.3;
  const double tonal = (f.voiced_fraction - 0.3) / 0.35;
  const double sustained = (f.sustain - 0.9) / 0.2;
  return {std::tanh(bright),                                       // pitch, centroid -> lightness
          std::tanh(0.5 * loud + 0.5 * bright),                    // loud, bright -> saturated
          std::tanh(0.4 * loud + 0.8 * attack),                    // loud, sharp attack -> contrast
          std::tanh(0.5 * loud - 0.5 * bright),                    // loud, low -> large shapes
          std::tanh((noisy + rough + rate) / 3.0),                 // noisy, rough, dense onsets -> busy, jagged
          std::tanh(0.5 * rate + 0.5 * attack),                    // fast, percussive -> oblique, angular
          std::tanh(yellow),                                       // high roll-off -> warm (yellow), low -> blue
          std::tanh(0.5 * (tonal + sustained - rough - noisy)),    // sustained, tonal -> long smooth strokes
          std::tanh(0.5 * sustained - 0.8 * attack)};              // steady -> horizontal, percussive -> vertical
}

std::vector<double> CrossModalImageEncoder::encode_descriptors(const ImageDescriptors& descriptors) {
  const auto axes = image_head<double>(descriptors.values);
  return {axes.begin(), axes.end()};
}

std::vector<double> CrossModalImageEncoder::encode(const Image& image) const {
  return encode_descriptors(compute_descriptors(image));
}

std::vector<double> CrossModalImageEncoder::encode_backward(const Image& image, const EmbeddingLossGrad& loss_grad,
                                                            double scale, std::span<double> grad_image,
                                                            GuidanceWorkspace& workspace) const {
  // The descriptors of the analysis frame (docs/guidance.md, "Speed").
  detail::GuidanceBuffers& b = workspace.buffers();
  const LabImage& lab = detail::analysis_frame(image, b).lab;
  detail::frame_descriptors(b);
  const auto vars = detail::seed<kDescriptorCount>(b.descriptors.d.values);
  const auto out = image_head(vars);
  std::vector<double> value(kSharedAxes);
  for (int k = 0; k < kSharedAxes; ++k) value[k] = out[k].value();
  const std::vector<double> dvalue = loss_grad(value);
  std::array<double, kDescriptorCount> ddesc{};
  for (int k = 0; k < kSharedAxes; ++k)
    for (int j = 0; j < kDescriptorCount; ++j) ddesc[j] += dvalue[k] * out[k].derivatives()[j];
  // Written in full by descriptors_lab_gradient: no need to zero them.
  b.lab_grad.sized(lab.pixels());
  detail::descriptors_lab_gradient(lab, b.descriptors, ddesc, b.lab_grad.L, b.lab_grad.a, b.lab_grad.b);
  detail::spread_frame_gradient(b, b.lab_grad.L, b.lab_grad.a, b.lab_grad.b, scale, grad_image);
  return value;
}

}  // namespace sfrida::planner
