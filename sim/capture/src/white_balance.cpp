#include "sfrida/capture/white_balance.hpp"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace sfrida::sim {

void white_balance(Image& image) {
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  if (n == 0) return;
  for (int c = 0; c < 3; ++c) {
    std::vector<double> ch(n);
    for (std::size_t i = 0; i < n; ++i) ch[i] = image.rgb[3 * i + static_cast<std::size_t>(c)];
    const std::size_t k = std::min(n - 1, static_cast<std::size_t>(0.98 * static_cast<double>(n)));
    std::nth_element(ch.begin(), ch.begin() + static_cast<std::ptrdiff_t>(k), ch.end());
    const double white = ch[k];
    if (white < 0.2) continue;  // not a canvas photo worth correcting
    for (std::size_t i = 0; i < n; ++i) {
      double& v = image.rgb[3 * i + static_cast<std::size_t>(c)];
      v = std::clamp(v / white, 0.0, 1.0);
    }
  }
}

}  // namespace sfrida::sim
