#pragma once
// An independent judge of paintings (issue #18; docs/guidance.md#the-survey-as-a-benchmark):
// a nearest-centroid classifier on simple image statistics that are computed
// here, from the sRGB pixels, and share no code with the guidance encoders
// (no CIELAB, no image_descriptors, no analysis frame). It is fitted on the
// paintings of the design split and only applied to the held-out ones.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "sfrida/core/image.hpp"

namespace sfrida::bench {

/// Names of image_statistics(), in order.
inline const std::vector<std::string> kJudgeStatistics = {
    "mean grey",      "std grey",       "mean chroma",   "red - blue",      "green - magenta",
    "mean |d/dx|",    "mean |d/dy|",    "painted share", "block std grey",  "ink height"};

/// Ten simple statistics of an image: grey = (R + G + B) / 3, chroma =
/// max - min of the channels, forward differences of grey, the share of
/// pixels that are not near-white, the std of the means of an 8 x 8 grid of
/// blocks and the height (0 bottom .. 1 top) of the centre of the ink
/// (1 - grey).
inline std::vector<double> image_statistics(const Image& im) {
  const int w = im.width, h = im.height;
  const double n = static_cast<double>(w) * h;
  double sg = 0, sgg = 0, sc = 0, srb = 0, sgm = 0, sdx = 0, sdy = 0, painted = 0, ink = 0, ink_y = 0;
  std::vector<double> grey(static_cast<std::size_t>(w) * h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double r = im.at(u, v, 0), g = im.at(u, v, 1), b = im.at(u, v, 2);
      const double y = (r + g + b) / 3.0;
      grey[static_cast<std::size_t>(v) * w + u] = y;
      sg += y;
      sgg += y * y;
      const double c = std::max({r, g, b}) - std::min({r, g, b});
      sc += c;
      srb += r - b;
      sgm += g - 0.5 * (r + b);
      painted += (y < 0.9 || c > 0.1) ? 1.0 : 0.0;
      ink += 1.0 - y;
      ink_y += (1.0 - y) * (1.0 - (v + 0.5) / h);
    }
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (u + 1 < w) sdx += std::abs(grey[i + 1] - grey[i]);
      if (v + 1 < h) sdy += std::abs(grey[i + w] - grey[i]);
    }
  constexpr int kGrid = 8;
  double bm = 0, bmm = 0;
  for (int by = 0; by < kGrid; ++by)
    for (int bx = 0; bx < kGrid; ++bx) {
      double s = 0;
      int cnt = 0;
      for (int v = by * h / kGrid; v < (by + 1) * h / kGrid; ++v)
        for (int u = bx * w / kGrid; u < (bx + 1) * w / kGrid; ++u, ++cnt) s += grey[static_cast<std::size_t>(v) * w + u];
      const double m = s / std::max(cnt, 1);
      bm += m;
      bmm += m * m;
    }
  bm /= kGrid * kGrid;
  const double mean = sg / n;
  return {mean,
          std::sqrt(std::max(0.0, sgg / n - mean * mean)),
          sc / n,
          srb / n,
          sgm / n,
          sdx / n,
          sdy / n,
          painted / n,
          std::sqrt(std::max(0.0, bmm / (kGrid * kGrid) - bm * bm)),
          ink > 0 ? ink_y / ink : 0.5};
}

/// Nearest class centroid in statistics standardised by the pooled
/// within-class spread of the fitting set (Euclidean distance).
class NearestCentroidJudge {
 public:
  /// `x[i]` the statistics of painting i, `label[i]` its class in [0, classes).
  NearestCentroidJudge(const std::vector<std::vector<double>>& x, const std::vector<int>& label, int classes) {
    const std::size_t d = x.empty() ? 0 : x.front().size();
    centroid_.assign(static_cast<std::size_t>(classes), std::vector<double>(d, 0.0));
    std::vector<int> count(static_cast<std::size_t>(classes), 0);
    for (std::size_t i = 0; i < x.size(); ++i) {
      for (std::size_t k = 0; k < d; ++k) centroid_[label[i]][k] += x[i][k];
      ++count[label[i]];
    }
    for (int c = 0; c < classes; ++c)
      for (auto& v : centroid_[c]) v /= std::max(count[c], 1);
    scale_.assign(d, 0.0);
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t k = 0; k < d; ++k) {
        const double e = x[i][k] - centroid_[label[i]][k];
        scale_[k] += e * e;
      }
    for (auto& s : scale_) s = std::sqrt(s / std::max<std::size_t>(1, x.size() - classes)) + 1e-9;
  }
  double distance(const std::vector<double>& x, int c) const {
    double s = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double e = (x[k] - centroid_[c][k]) / scale_[k];
      s += e * e;
    }
    return std::sqrt(s);
  }
  int classify(const std::vector<double>& x) const {
    int best = 0;
    for (int c = 1; c < static_cast<int>(centroid_.size()); ++c)
      if (distance(x, c) < distance(x, best)) best = c;
    return best;
  }

 private:
  std::vector<std::vector<double>> centroid_;
  std::vector<double> scale_;
};

}  // namespace sfrida::bench
