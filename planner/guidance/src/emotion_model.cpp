#include "sfrida/guidance/emotion_model.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string>

#include "guidance_autodiff.hpp"
#include "guidance_buffers.hpp"
#include "sfrida/core/error.hpp"

namespace sfrida::planner {
namespace {

constexpr std::array<std::string_view, kEmotionCount> kNames = {
    "amusement", "awe", "contentment", "excitement", "anger", "disgust", "fear", "sadness", "something else"};

// Pleasure and arousal of each emotion: its direction on Russell's (1980)
// circumplex (the angle of its nearest circumplex term: amusement "delighted"
// 24.9 deg, awe "astonished" 69.8, contentment "content" 323.0, excitement
// "excited" 48.6, anger "angry" 99.0, disgust "annoyed" 123.0, fear "afraid"
// 116.0, sadness "sad" 207.5) at one radius, as the circumplex places its
// terms near a circle; "something else" is the neutral centre. The radius
// keeps every target inside what mean L* and C* can reach through tanh
// (|B|, |S| <= 0.95 after inverting Valdez & Mehrabian).
// Dominance (used by the speech model only; see emotion_head): Mehrabian's
// anger and fear (Gebhard 2005, ALMA), the others from the nearest
// published terms (joy, admiration, relaxed/satisfied, elated, disliking,
// distress/sad).
constexpr std::array<double, kEmotionCount> kCircumplexDeg = {24.9, 69.8, 323.0, 48.6, 99.0, 123.0, 116.0, 207.5, 0.0};
constexpr std::array<double, kEmotionCount> kDominance = {0.30, -0.40, 0.30, 0.30, 0.25, 0.10, -0.43, -0.40, 0.00};
constexpr double kCircumplexRadius = 0.6;

const std::array<std::array<double, 3>, kEmotionCount>& prototypes() {
  static const auto table = [] {
    std::array<std::array<double, 3>, kEmotionCount> t{};
    for (int k = 0; k + 1 < kEmotionCount; ++k) {
      const double rad = kCircumplexDeg[k] * std::numbers::pi / 180.0;
      t[k] = {kCircumplexRadius * std::cos(rad), kCircumplexRadius * std::sin(rad), kDominance[k]};
    }
    return t;
  }();
  return table;
}

// ArtEmis label shares (docs/guidance.md#artemis-label-shares): the prior of the classifier.
constexpr std::array<double, kEmotionCount> kShare = {0.100, 0.160, 0.277, 0.083, 0.015,
                                                      0.049, 0.091, 0.108, 0.116};
constexpr double kPadSigma = 0.25;
constexpr double kStrokeSigma = 0.45;
constexpr double kPriorWeight = 0.5;

// Hue associations (Kaya & Epps 2004; Wexner 1954; Jonauskaite et al. 2020):
// rows red, yellow, green, blue, purple; columns the nine emotions.
constexpr std::array<std::array<double, kEmotionCount>, 5> kHueCue = {{
    {0.5, 0.0, 0.0, 1.0, 1.5, 0.0, 0.5, 0.0, 0.0},   // red: anger, excitement (love, danger)
    {1.5, 0.0, 0.5, 1.0, 0.0, 0.5, 0.0, -0.5, 0.0},  // yellow: amusement, excitement, happiness
    {0.0, 0.5, 1.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0},   // green: contentment (nature), disgust (sickly)
    {0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0},   // blue: calm, awe (sky, sea), sadness
    {0.0, 1.5, 0.0, 0.0, 0.0, 0.0, 0.5, 0.5, 0.0},   // purple: awe, mystery
}};
constexpr double kHueGain = 1.5;  // hue memberships are ~0..0.5; this makes a full one worth ~1.5 logits

// What the colour model reads: Valdez & Mehrabian's PAD from brightness and
// saturation, and, apart from it, the arousal the strokes convey.
template <class T>
struct ImageCues {
  std::array<T, 3> pad;
  T stroke_arousal;
};

template <class T>
ImageCues<T> image_cues(const std::array<T, kDescriptorCount>& d) {
  using std::tanh;
  const auto at = [&](Descriptor x) -> const T& { return d[static_cast<int>(x)]; };
  // Standardised brightness and saturation (L* and C* about a mid grey).
  const T B = tanh((at(Descriptor::mean_lightness) - 50.0) / 20.0);
  const T S = tanh((at(Descriptor::mean_chroma) - 25.0) / 15.0);
  // Valdez & Mehrabian (1994): docs/guidance.md#pad-from-brightness-and-saturation.
  const T P = 0.69 * B + 0.22 * S;
  const T A = -0.31 * B + 0.60 * S;
  const T D = -0.76 * B + 0.32 * S;
  // Stroke arousal (docs/guidance.md#emotion, "stroke arousal"): contrast and
  // busy edges (Berlyne 1971), broken crossing strokes against long smooth
  // parallel ones (Lundholm 1921; Poffenberger & Barrows 1924), oblique
  // against horizontal lines (Arnheim 1974; Poffenberger & Barrows 1924).
  const T K = (tanh((at(Descriptor::lightness_std) - 20.0) / 10.0) + tanh((at(Descriptor::edge_density) - 2.5) / 1.5) +
               tanh((0.6 - at(Descriptor::coherence)) / 0.1) + tanh((at(Descriptor::diagonality) - 0.4) / 0.15) -
               tanh(at(Descriptor::horizontality) / 0.15)) /
              5.0;
  return {{P, A, D}, K};
}

double value_of(double x) { return x; }
template <int N>
double value_of(const detail::Ad<N>& x) {
  return x.value();
}

// Scores from the cues. `stroke_arousal` null: a PAD point only (speech),
// whose dominance is measured apart from pleasure and arousal, so it counts;
// the colour model's dominance is a function of the same B and S as its
// pleasure and arousal, so it would only count brightness twice: not used.
template <class T>
std::array<T, kEmotionCount> emotion_head(const std::array<T, 3>& pad, const T* stroke_arousal,
                                          const std::array<T, 5>& hue) {
  using std::exp;
  const auto& proto = prototypes();
  std::array<T, kEmotionCount> logit;
  for (int k = 0; k < kEmotionCount; ++k) {
    const T dp = pad[0] - proto[k][0], da = pad[1] - proto[k][1];
    T dist = dp * dp + da * da;
    if (!stroke_arousal) {
      const T dd = pad[2] - proto[k][2];
      dist = dist + dd * dd;
    }
    logit[k] = -dist / (2.0 * kPadSigma * kPadSigma) + kPriorWeight * std::log(kShare[k]);
    if (stroke_arousal) {
      const T dk = *stroke_arousal - proto[k][1];
      logit[k] = logit[k] - dk * dk / (2.0 * kStrokeSigma * kStrokeSigma);
    }
    for (int h = 0; h < 5; ++h) logit[k] = logit[k] + kHueGain * kHueCue[h][k] * hue[h];
  }
  T mx = logit[0];
  for (int k = 1; k < kEmotionCount; ++k)
    if (value_of(logit[k]) > value_of(mx)) mx = logit[k];
  std::array<T, kEmotionCount> out;
  T sum = 0.0 * mx;
  for (int k = 0; k < kEmotionCount; ++k) {
    out[k] = exp(logit[k] - mx);
    sum = sum + out[k];
  }
  for (int k = 0; k < kEmotionCount; ++k) out[k] = out[k] / sum;
  return out;
}

// The regression to the target's place: the weighted mean, over the target's
// emotions, of the negative log of each one's own Gaussians (colour (P, A)
// about (P_k, A_k), stroke arousal K about A_k), times `weight`. Unlike the
// softmax share, which only ranks the target above its neighbours and so
// grows as the painting moves away from them, this is smallest at the
// target's place (for a mix, at the weighted mean of its places).
template <class T>
T place_loss(const ImageCues<T>& cues, const EmotionVector& target, double weight) {
  double total = 0.0;
  for (double w : target) total += w;
  const auto& proto = prototypes();
  T loss = 0.0 * cues.stroke_arousal;
  for (int k = 0; k < kEmotionCount; ++k) {
    if (target[k] <= 0.0) continue;
    const T dp = cues.pad[0] - proto[k][0], da = cues.pad[1] - proto[k][1], dk = cues.stroke_arousal - proto[k][1];
    const T nll = (dp * dp + da * da) / (2.0 * kPadSigma * kPadSigma) + dk * dk / (2.0 * kStrokeSigma * kStrokeSigma);
    loss = loss + (weight * target[k] / total) * nll;
  }
  return loss;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::span<const std::string_view, kEmotionCount> emotion_names() { return kNames; }

std::optional<int> emotion_index(std::string_view name) {
  std::string n = lower(name);
  std::replace(n.begin(), n.end(), '_', ' ');
  std::replace(n.begin(), n.end(), '-', ' ');
  for (int k = 0; k < kEmotionCount; ++k)
    if (n == kNames[k]) return k;
  return std::nullopt;
}

EmotionVector parse_emotion_name(std::string_view name) {
  const auto k = emotion_index(name);
  if (!k) {
    std::string valid;
    for (auto n : kNames) valid += (valid.empty() ? "" : ", ") + std::string(n);
    throw InputError("--emotion", "", "unknown emotion '" + std::string(name) + "' (one of: " + valid + ")");
  }
  EmotionVector e{};
  e[*k] = 1.0;
  return e;
}

EmotionVector parse_emotion_weights(std::string_view text) {
  EmotionVector e{};
  int count = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    std::string item(text.substr(pos, comma - pos));
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || ptr != item.data() + item.size() || !std::isfinite(v))
      throw InputError("--emotion-weights", "[" + std::to_string(count) + "]", "'" + item + "' is not a number");
    if (v < 0.0)
      throw InputError("--emotion-weights", "[" + std::to_string(count) + "]", "weight " + item + " must be >= 0");
    if (count < kEmotionCount) e[count] = v;
    ++count;
    pos = comma + 1;
  }
  if (count != kEmotionCount)
    throw InputError("--emotion-weights", "", "needs 9 comma-separated weights (got " + std::to_string(count) + ")");
  double sum = 0.0;
  for (double v : e) sum += v;
  if (sum <= 0.0) throw InputError("--emotion-weights", "", "weights are all zero");
  return e;
}

Pad emotion_prototype(int emotion) {
  const auto& p = prototypes().at(static_cast<std::size_t>(emotion));
  return {p[0], p[1], p[2]};
}

EmotionVector emotions_from_pad(const Pad& pad, const EmotionVector& extra_logits) {
  std::array<double, 5> no_hue{};
  auto e = emotion_head<double>({pad.pleasure, pad.arousal, pad.dominance}, nullptr, no_hue);
  if (std::any_of(extra_logits.begin(), extra_logits.end(), [](double v) { return v != 0.0; })) {
    double sum = 0.0;
    for (int k = 0; k < kEmotionCount; ++k) sum += (e[k] *= std::exp(extra_logits[k]));
    for (double& v : e) v /= sum;
  }
  return e;
}

int top_emotion(const EmotionVector& e) {
  return static_cast<int>(std::max_element(e.begin(), e.end()) - e.begin());
}

Pad ColorEmotionModel::pad_from_descriptors(const ImageDescriptors& d) {
  const auto p = image_cues<double>(d.values).pad;
  return {p[0], p[1], p[2]};
}

double ColorEmotionModel::stroke_arousal(const ImageDescriptors& d) { return image_cues<double>(d.values).stroke_arousal; }

EmotionVector ColorEmotionModel::from_descriptors(const ImageDescriptors& d) {
  const auto cues = image_cues<double>(d.values);
  std::array<double, 5> hue{};
  for (int h = 0; h < 5; ++h) hue[h] = d.values[static_cast<int>(Descriptor::hue_red) + h];
  return emotion_head<double>(cues.pad, &cues.stroke_arousal, hue);
}

EmotionVector ColorEmotionModel::predict(const Image& image) const {
  return from_descriptors(compute_descriptors(image));
}

double ColorEmotionModel::place_backward(const ImageDescriptors& desc, const EmotionVector& target, double weight,
                                         std::array<double, kDescriptorCount>& ddesc) {
  double total = 0.0;
  for (double w : target) total += w;
  if (weight == 0.0 || !(total > 0.0)) return 0.0;
  const auto vars = detail::seed<kDescriptorCount>(desc.values);
  const auto loss = place_loss(image_cues(vars), target, weight);
  for (int j = 0; j < kDescriptorCount; ++j) ddesc[j] += loss.derivatives()[j];
  return loss.value();
}

EmotionVector ColorEmotionModel::descriptor_backward(const ImageDescriptors& desc, const EmbeddingLossGrad& loss_grad,
                                                      std::array<double, kDescriptorCount>& ddesc) {
  const auto vars = detail::seed<kDescriptorCount>(desc.values);
  const auto cues = image_cues(vars);
  std::array<detail::Ad<kDescriptorCount>, 5> hue;
  for (int h = 0; h < 5; ++h) hue[h] = vars[static_cast<int>(Descriptor::hue_red) + h];
  const auto out = emotion_head(cues.pad, &cues.stroke_arousal, hue);
  std::vector<double> value(kEmotionCount);
  for (int k = 0; k < kEmotionCount; ++k) value[k] = out[k].value();
  const std::vector<double> dvalue = loss_grad(value);
  for (int k = 0; k < kEmotionCount; ++k)
    for (int j = 0; j < kDescriptorCount; ++j) ddesc[j] += dvalue[k] * out[k].derivatives()[j];
  EmotionVector e{};
  std::copy(value.begin(), value.end(), e.begin());
  return e;
}

EmotionVector ColorEmotionModel::predict_backward(const Image& image, const EmbeddingLossGrad& loss_grad, double scale,
                                                   std::span<double> grad_image, GuidanceWorkspace& workspace) const {
  double unused = 0.0;
  return predict_backward_to_place(image, loss_grad, {}, 0.0, unused, scale, grad_image, workspace);
}

EmotionVector ColorEmotionModel::predict_backward_to_place(const Image& image, const EmbeddingLossGrad& loss_grad,
                                                            const EmotionVector& target, double place_weight,
                                                            double& loss, double scale, std::span<double> grad_image,
                                                            GuidanceWorkspace& workspace) const {
  // The descriptors of the analysis frame (docs/guidance.md, "Speed").
  detail::GuidanceBuffers& b = workspace.buffers();
  const LabImage& lab = detail::analysis_frame(image, b).lab;
  detail::frame_descriptors(b);
  std::array<double, kDescriptorCount> ddesc{};
  const EmotionVector e = descriptor_backward(b.descriptors.d, loss_grad, ddesc);
  loss += place_backward(b.descriptors.d, target, place_weight, ddesc);
  if (scale == 0.0) return e;
  // Written in full by descriptors_lab_gradient: no need to zero them.
  b.lab_grad.sized(lab.pixels());
  detail::descriptors_lab_gradient(lab, b.descriptors, ddesc, b.lab_grad.L, b.lab_grad.a, b.lab_grad.b);
  detail::spread_frame_gradient(b, b.lab_grad.L, b.lab_grad.a, b.lab_grad.b, scale, grad_image);
  return e;
}

std::span<const SpeechEmotionLabel> speech_emotion_labels() {
  // The paper's Table 1 (amusement 0, awe 1, contentment 2, excitement 3,
  // anger 4, disgust 5, fear 6, sadness 7, something else 8). Awe has no
  // speech label in any of the five datasets.
  static constexpr SpeechEmotionLabel kTable[] = {
      {"RAVDESS", "happy", 0},    {"CREMA-D", "HAP", 0},      {"TESS", "happy", 0},      {"IEMOCAP", "hap", 0},
      {"IEMOCAP", "exc", 0},      {"RAVDESS", "angry", 4},    {"CREMA-D", "ANG", 4},     {"TESS", "angry", 4},
      {"SAVEE", "a", 4},          {"IEMOCAP", "fru", 4},      {"IEMOCAP", "ang", 4},     {"RAVDESS", "calm", 2},
      {"RAVDESS", "disgust", 5},  {"CREMA-D", "DIS", 5},      {"TESS", "disgust", 5},    {"SAVEE", "d", 5},
      {"IEMOCAP", "dis", 5},      {"RAVDESS", "surprise", 3}, {"TESS", "surprise", 3},   {"SAVEE", "su", 3},
      {"IEMOCAP", "sur", 3},      {"RAVDESS", "fear", 6},     {"CREMA-D", "FEA", 6},     {"TESS", "fear", 6},
      {"SAVEE", "f", 6},          {"IEMOCAP", "fea", 6},      {"RAVDESS", "sad", 7},     {"CREMA-D", "SAD", 7},
      {"TESS", "sad", 7},         {"SAVEE", "sa", 7},         {"IEMOCAP", "sad", 7},     {"RAVDESS", "neutral", 8},
      {"CREMA-D", "NEU", 8},      {"TESS", "neutral", 8},     {"SAVEE", "n", 8},         {"IEMOCAP", "neu", 8},
      {"IEMOCAP", "xxx", 8},      {"IEMOCAP", "oth", 8},
  };
  return kTable;
}

std::optional<int> artemis_emotion_of(std::string_view dataset, std::string_view label) {
  const std::string ds = lower(dataset), lb = lower(label);
  for (const auto& row : speech_emotion_labels())
    if (lower(row.dataset) == ds && lower(row.label) == lb) return row.emotion;
  return std::nullopt;
}

}  // namespace sfrida::planner
