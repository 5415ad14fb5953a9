#include "image_filters.hpp"

#include <cmath>

namespace sfrida::detail {
namespace {

std::vector<double> kernel(double sigma) {
  const int r = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<double> k(static_cast<std::size_t>(2 * r + 1));
  double s = 0.0;
  for (int i = -r; i <= r; ++i) s += (k[static_cast<std::size_t>(i + r)] = std::exp(-0.5 * i * i / (sigma * sigma)));
  for (double& v : k) v /= s;
  return k;
}

// Zero-padded separable convolution with a symmetric kernel (self-adjoint).
Map conv_sep(const Map& x, int w, int h, const std::vector<double>& k) {
  const int r = static_cast<int>(k.size() / 2);
  Map tmp(x.size(), 0.0), out(x.size(), 0.0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      double s = 0.0;
      for (int j = -r; j <= r; ++j) {
        const int uu = u + j;
        if (uu >= 0 && uu < w) s += k[static_cast<std::size_t>(j + r)] * x[static_cast<std::size_t>(v) * w + uu];
      }
      tmp[static_cast<std::size_t>(v) * w + u] = s;
    }
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      double s = 0.0;
      for (int j = -r; j <= r; ++j) {
        const int vv = v + j;
        if (vv >= 0 && vv < h) s += k[static_cast<std::size_t>(j + r)] * tmp[static_cast<std::size_t>(vv) * w + u];
      }
      out[static_cast<std::size_t>(v) * w + u] = s;
    }
  return out;
}

// The blur's per-pixel normaliser; the same few sizes recur every iteration.
const Map& border_weights(int w, int h, double sigma, const std::vector<double>& k) {
  struct Entry {
    int w, h;
    double sigma;
    Map n;
  };
  thread_local std::vector<Entry> cache;
  for (const auto& e : cache)
    if (e.w == w && e.h == h && e.sigma == sigma) return e.n;
  if (cache.size() > 16) cache.clear();
  cache.push_back({w, h, sigma, conv_sep(Map(static_cast<std::size_t>(w) * h, 1.0), w, h, k)});
  return cache.back().n;
}

}  // namespace

Map blur(const Map& x, int w, int h, double sigma) {
  const auto k = kernel(sigma);
  Map y = conv_sep(x, w, h, k);
  const Map& n = border_weights(w, h, sigma, k);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] /= n[i];
  return y;
}

Map blur_backward(const Map& gy, int w, int h, double sigma) {
  const auto k = kernel(sigma);
  const Map& n = border_weights(w, h, sigma, k);
  Map scaled(gy.size());
  for (std::size_t i = 0; i < gy.size(); ++i) scaled[i] = gy[i] / n[i];
  return conv_sep(scaled, w, h, k);
}

Map diff_x(const Map& x, int w, int h) {
  Map y(x.size(), 0.0);
  for (int v = 0; v < h; ++v)
    for (int u = 1; u + 1 < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      y[i] = 0.5 * (x[i + 1] - x[i - 1]);
    }
  return y;
}

Map diff_x_backward(const Map& gy, int w, int h) {
  Map g(gy.size(), 0.0);
  for (int v = 0; v < h; ++v)
    for (int u = 1; u + 1 < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      g[i + 1] += 0.5 * gy[i];
      g[i - 1] -= 0.5 * gy[i];
    }
  return g;
}

Map diff_y(const Map& x, int w, int h) {
  Map y(x.size(), 0.0);
  for (int v = 1; v + 1 < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      y[i] = 0.5 * (x[i + w] - x[i - w]);
    }
  return y;
}

Map diff_y_backward(const Map& gy, int w, int h) {
  Map g(gy.size(), 0.0);
  for (int v = 1; v + 1 < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      g[i + w] += 0.5 * gy[i];
      g[i - w] -= 0.5 * gy[i];
    }
  return g;
}

Map diff_xx(const Map& x, int w, int h) {
  Map y(x.size(), 0.0);
  for (int v = 0; v < h; ++v)
    for (int u = 1; u + 1 < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      y[i] = x[i + 1] - 2.0 * x[i] + x[i - 1];
    }
  return y;
}

Map diff_yy(const Map& x, int w, int h) {
  Map y(x.size(), 0.0);
  for (int v = 1; v + 1 < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      y[i] = x[i + w] - 2.0 * x[i] + x[i - w];
    }
  return y;
}

Map diff_xx_backward(const Map& gy, int w, int h) {
  Map g(gy.size(), 0.0);
  for (int v = 0; v < h; ++v)
    for (int u = 1; u + 1 < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      g[i + 1] += gy[i];
      g[i] -= 2.0 * gy[i];
      g[i - 1] += gy[i];
    }
  return g;
}

Map diff_yy_backward(const Map& gy, int w, int h) {
  Map g(gy.size(), 0.0);
  for (int v = 1; v + 1 < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      g[i + w] += gy[i];
      g[i] -= 2.0 * gy[i];
      g[i - w] += gy[i];
    }
  return g;
}

Map downsample2(const Map& x, int w, int h) {
  const int w2 = w / 2, h2 = h / 2;
  Map y(static_cast<std::size_t>(w2) * h2);
  for (int v = 0; v < h2; ++v)
    for (int u = 0; u < w2; ++u) {
      const std::size_t i = static_cast<std::size_t>(2 * v) * w + 2 * u;
      y[static_cast<std::size_t>(v) * w2 + u] = 0.25 * (x[i] + x[i + 1] + x[i + w] + x[i + w + 1]);
    }
  return y;
}

Map downsample2_backward(const Map& gy, int w, int h) {
  const int w2 = w / 2, h2 = h / 2;
  Map g(static_cast<std::size_t>(w) * h, 0.0);
  for (int v = 0; v < h2; ++v)
    for (int u = 0; u < w2; ++u) {
      const double d = 0.25 * gy[static_cast<std::size_t>(v) * w2 + u];
      const std::size_t i = static_cast<std::size_t>(2 * v) * w + 2 * u;
      g[i] += d;
      g[i + 1] += d;
      g[i + w] += d;
      g[i + w + 1] += d;
    }
  return g;
}

}  // namespace sfrida::detail
