#pragma once
// An independent colour-emotion judge (issue #18; docs/guidance.md#the-emotion-survey):
// pleasure, arousal and dominance from the brightness and saturation of a
// painting after Valdez & Mehrabian (1994), computed here from the sRGB
// pixels through HSL, sharing no code with the optimised model (no CIELAB,
// no image_descriptors, no hue cues, no prior, no composition terms).
//
// Valdez & Mehrabian regressed PAD on standardised brightness B and
// saturation S of colour samples:
//   P = 0.69 B + 0.22 S,  A = -0.31 B + 0.60 S,  D = -0.76 B + 0.32 S.
// Their B and S were standardised over their sample set; here they are
// standardised over the candidate paintings being compared (a relative
// judgement, as a rater comparing the candidates side by side).
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "sfrida/core/image.hpp"

namespace sfrida::bench {

/// Mean HSL lightness and saturation of an image, each in [0, 1].
struct BrightnessSaturation {
  double brightness{}, saturation{};
};

inline BrightnessSaturation hsl_means(const Image& im) {
  double sl = 0, ss = 0;
  const double n = static_cast<double>(im.width) * im.height;
  for (int v = 0; v < im.height; ++v)
    for (int u = 0; u < im.width; ++u) {
      const double r = im.at(u, v, 0), g = im.at(u, v, 1), b = im.at(u, v, 2);
      const double mx = std::max({r, g, b}), mn = std::min({r, g, b});
      const double l = 0.5 * (mx + mn);
      const double d = mx - mn;
      sl += l;
      ss += d < 1e-9 ? 0.0 : d / (1.0 - std::abs(2.0 * l - 1.0) + 1e-9);
    }
  return {sl / n, ss / n};
}

/// PAD of each candidate, from B and S standardised over the candidates.
inline std::vector<std::array<double, 3>> valdez_mehrabian_pad(const std::vector<Image>& candidates) {
  std::vector<BrightnessSaturation> bs;
  for (const auto& im : candidates) bs.push_back(hsl_means(im));
  const auto z = [&](auto field) {
    double m = 0, mm = 0;
    for (const auto& x : bs) {
      m += x.*field;
      mm += x.*field * (x.*field);
    }
    m /= bs.size();
    const double sd = std::sqrt(std::max(1e-12, mm / bs.size() - m * m));
    std::vector<double> out;
    for (const auto& x : bs) out.push_back((x.*field - m) / sd);
    return out;
  };
  const auto B = z(&BrightnessSaturation::brightness), S = z(&BrightnessSaturation::saturation);
  std::vector<std::array<double, 3>> pad;
  for (std::size_t i = 0; i < bs.size(); ++i)
    pad.push_back({0.69 * B[i] + 0.22 * S[i], -0.31 * B[i] + 0.60 * S[i], -0.76 * B[i] + 0.32 * S[i]});
  return pad;
}

}  // namespace sfrida::bench

namespace sfrida::bench {

/// The direction of each ArtEmis emotion in the pleasure-arousal plane: the
/// angle of the nearest term of Russell's (1980) circumplex (amusement
/// "delighted" 24.9 deg, awe "astonished" 69.8, contentment "content" 323.0,
/// excitement "excited" 48.6, anger "angry" 99.0, disgust "annoyed" 123.0,
/// fear "afraid" 116.0, sadness "sad" 207.5); "something else" has none (the
/// judge takes the candidate nearest the neutral point for it).
inline constexpr std::array<double, 9> kCircumplexDeg = {24.9, 69.8, 323.0, 48.6, 99.0, 123.0, 116.0, 207.5, -1.0};

/// For each emotion, the candidate whose judged (pleasure, arousal) points
/// most nearly its way (cosine), or for "something else" the one nearest 0.
inline std::vector<int> judge_choices(const std::vector<std::array<double, 3>>& pad) {
  std::vector<int> choice;
  for (double deg : kCircumplexDeg) {
    int best = 0;
    double best_score = -1e300;
    for (std::size_t i = 0; i < pad.size(); ++i) {
      const double p = pad[i][0], a = pad[i][1], norm = std::hypot(p, a) + 1e-12;
      const double rad = deg * 3.14159265358979323846 / 180.0;
      const double score = deg < 0 ? -norm : (p * std::cos(rad) + a * std::sin(rad)) / norm;
      if (score > best_score) {
        best_score = score;
        best = static_cast<int>(i);
      }
    }
    choice.push_back(best);
  }
  return choice;
}

}  // namespace sfrida::bench
