#include "sfrida/planner/image_losses.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

// SSIM as in Wang, Bovik, Sheikh & Simoncelli (2004): an 11x11 Gaussian
// window (sigma 1.5), C1 = (0.01 L)^2, C2 = (0.03 L)^2 with L = 1. The window
// runs over every pixel with a mirrored border (OpenCV's BORDER_REFLECT_101,
// as in OpenCV's SSIM tutorial), so images of any size work. The filter is
// written as an explicit linear operator so that its transpose (the backward
// pass) handles the border exactly. docs/stroke_model.md gives the gradient.

namespace sfrida {
namespace {

constexpr int kRadius = 5;  // 11 taps
constexpr double kSigma = 1.5;
constexpr double kC1 = 0.01 * 0.01;
constexpr double kC2 = 0.03 * 0.03;

void check_same_size(const Image& a, const Image& b, const char* what) {
  if (a.width != b.width || a.height != b.height || a.rgb.size() != b.rgb.size() ||
      a.rgb.size() != 3 * static_cast<std::size_t>(a.width) * a.height || a.width < 1 || a.height < 1)
    throw std::invalid_argument(std::string(what) + ": images are " + std::to_string(a.width) + "x" +
                                std::to_string(a.height) + " and " + std::to_string(b.width) + "x" +
                                std::to_string(b.height));
}

void check_grad_size(std::span<double> grad, const Image& img, const char* what) {
  if (!grad.empty() && grad.size() != img.rgb.size())
    throw std::invalid_argument(std::string(what) + ": the gradient has " + std::to_string(grad.size()) +
                                " values, the image " + std::to_string(img.rgb.size()));
}

const std::array<double, 2 * kRadius + 1>& gauss_taps() {
  static const std::array<double, 2 * kRadius + 1> taps = [] {
    std::array<double, 2 * kRadius + 1> t{};
    double sum = 0.0;
    for (int i = 0; i < 2 * kRadius + 1; ++i) {
      const double x = i - kRadius;
      t[i] = std::exp(-x * x / (2.0 * kSigma * kSigma));
      sum += t[i];
    }
    for (double& v : t) v /= sum;
    return t;
  }();
  return taps;
}

/// Mirrored index (gfedcb|abcdefgh|gfedcba), repeated for short axes.
int reflect101(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) {
    if (i < 0) i = -i;
    if (i >= n) i = 2 * (n - 1) - i;
  }
  return i;
}

/// The separable Gaussian window on one w x h plane, forward and transposed.
class GaussWindow {
 public:
  GaussWindow(int w, int h) : w_(w), h_(h), tmp_(static_cast<std::size_t>(w) * h) {
    auto table = [](int n) {
      std::vector<int> idx(static_cast<std::size_t>(n) * (2 * kRadius + 1));
      for (int i = 0; i < n; ++i)
        for (int k = 0; k <= 2 * kRadius; ++k) idx[static_cast<std::size_t>(i) * (2 * kRadius + 1) + k] = reflect101(i + k - kRadius, n);
      return idx;
    };
    ix_ = table(w);
    iy_ = table(h);
  }

  /// out = G in (rows, then columns).
  void apply(const std::vector<double>& in, std::vector<double>& out) {
    const auto& t = gauss_taps();
    out.assign(in.size(), 0.0);
    for (int v = 0; v < h_; ++v) {
      const double* row = &in[static_cast<std::size_t>(v) * w_];
      double* dst = &tmp_[static_cast<std::size_t>(v) * w_];
      for (int u = 0; u < w_; ++u) {
        const int* id = &ix_[static_cast<std::size_t>(u) * (2 * kRadius + 1)];
        double s = 0.0;
        for (int k = 0; k <= 2 * kRadius; ++k) s += t[k] * row[id[k]];
        dst[u] = s;
      }
    }
    for (int v = 0; v < h_; ++v) {
      const int* id = &iy_[static_cast<std::size_t>(v) * (2 * kRadius + 1)];
      double* dst = &out[static_cast<std::size_t>(v) * w_];
      for (int k = 0; k <= 2 * kRadius; ++k) {
        const double* src = &tmp_[static_cast<std::size_t>(id[k]) * w_];
        for (int u = 0; u < w_; ++u) dst[u] += t[k] * src[u];
      }
    }
  }

  /// gin = G^T gout.
  void apply_transpose(const std::vector<double>& gout, std::vector<double>& gin) {
    const auto& t = gauss_taps();
    std::fill(tmp_.begin(), tmp_.end(), 0.0);
    for (int v = 0; v < h_; ++v) {
      const int* id = &iy_[static_cast<std::size_t>(v) * (2 * kRadius + 1)];
      const double* src = &gout[static_cast<std::size_t>(v) * w_];
      for (int k = 0; k <= 2 * kRadius; ++k) {
        double* dst = &tmp_[static_cast<std::size_t>(id[k]) * w_];
        for (int u = 0; u < w_; ++u) dst[u] += t[k] * src[u];
      }
    }
    gin.assign(gout.size(), 0.0);
    for (int v = 0; v < h_; ++v) {
      const double* src = &tmp_[static_cast<std::size_t>(v) * w_];
      double* row = &gin[static_cast<std::size_t>(v) * w_];
      for (int u = 0; u < w_; ++u) {
        const int* id = &ix_[static_cast<std::size_t>(u) * (2 * kRadius + 1)];
        for (int k = 0; k <= 2 * kRadius; ++k) row[id[k]] += t[k] * src[u];
      }
    }
  }

 private:
  int w_, h_;
  std::vector<double> tmp_;
  std::vector<int> ix_, iy_;
};

/// One colour channel of an image as a plane.
std::vector<double> channel(const Image& img, int c) {
  std::vector<double> p(static_cast<std::size_t>(img.width) * img.height);
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = img.rgb[3 * i + static_cast<std::size_t>(c)];
  return p;
}

/// Mean SSIM of planes x and y over all pixels; when gx is given it receives
/// `scale` * d(mean SSIM)/dx (overwritten).
double ssim_plane(GaussWindow& G, const std::vector<double>& x, const std::vector<double>& y, double scale,
                  std::vector<double>* gx) {
  const std::size_t n = x.size();
  std::vector<double> xx(n), xy(n), yy(n);
  for (std::size_t i = 0; i < n; ++i) {
    xx[i] = x[i] * x[i];
    xy[i] = x[i] * y[i];
    yy[i] = y[i] * y[i];
  }
  std::vector<double> mx, my, exx, exy, eyy;
  G.apply(x, mx);
  G.apply(y, my);
  G.apply(xx, exx);
  G.apply(xy, exy);
  G.apply(yy, eyy);
  double sum = 0.0;
  const double inv_n = 1.0 / static_cast<double>(n);
  // Reuse the statistics' storage for the per-pixel derivatives.
  std::vector<double>& gm = xx;
  std::vector<double>& ge2 = yy;
  std::vector<double>& gexy = xy;
  for (std::size_t i = 0; i < n; ++i) {
    const double sxx = exx[i] - mx[i] * mx[i];
    const double syy = eyy[i] - my[i] * my[i];
    const double sxy = exy[i] - mx[i] * my[i];
    const double A1 = 2.0 * mx[i] * my[i] + kC1, A2 = 2.0 * sxy + kC2;
    const double B1 = mx[i] * mx[i] + my[i] * my[i] + kC1, B2 = sxx + syy + kC2;
    const double inv_b = 1.0 / (B1 * B2);
    const double S = A1 * A2 * inv_b;
    sum += S;
    if (gx) {
      const double w = scale * inv_n;
      gm[i] = w * (2.0 * my[i] * (A2 - A1) * inv_b - 2.0 * mx[i] * S * (1.0 / B1 - 1.0 / B2));
      ge2[i] = w * (-S / B2);
      gexy[i] = w * (2.0 * A1 * inv_b);
    }
  }
  if (gx) {
    std::vector<double> t1, t2, t3;
    G.apply_transpose(gm, t1);
    G.apply_transpose(ge2, t2);
    G.apply_transpose(gexy, t3);
    gx->resize(n);
    for (std::size_t i = 0; i < n; ++i) (*gx)[i] = t1[i] + 2.0 * x[i] * t2[i] + y[i] * t3[i];
  }
  return sum * inv_n;
}

/// Mean over the RGB channels of the mean SSIM; adds scale * d/d(a) into grad
/// (layout of Image::rgb) when given.
double ssim_image(const Image& a, const Image& b, double scale, std::span<double> grad) {
  GaussWindow G(a.width, a.height);
  double total = 0.0;
  std::vector<double> g;
  for (int c = 0; c < 3; ++c) {
    const auto x = channel(a, c), y = channel(b, c);
    total += ssim_plane(G, x, y, scale / 3.0, grad.empty() ? nullptr : &g);
    if (!grad.empty())
      for (std::size_t i = 0; i < g.size(); ++i) grad[3 * i + static_cast<std::size_t>(c)] += g[i];
  }
  return total / 3.0;
}

/// 2x2 box average (odd last row/column dropped).
Image half(const Image& img) {
  Image out(img.width / 2, img.height / 2);
  for (int v = 0; v < out.height; ++v)
    for (int u = 0; u < out.width; ++u)
      for (int c = 0; c < 3; ++c)
        out.at(u, v, c) = 0.25 * (img.at(2 * u, 2 * v, c) + img.at(2 * u + 1, 2 * v, c) + img.at(2 * u, 2 * v + 1, c) +
                                  img.at(2 * u + 1, 2 * v + 1, c));
  return out;
}

/// Transpose of half(): adds g_half / 4 to each of the four source pixels.
void half_transpose(const std::vector<double>& g_half, int hw, int hh, int full_w, std::vector<double>& g_full) {
  for (int v = 0; v < hh; ++v)
    for (int u = 0; u < hw; ++u)
      for (int c = 0; c < 3; ++c) {
        const double g = 0.25 * g_half[3 * (static_cast<std::size_t>(v) * hw + u) + c];
        for (int dv = 0; dv < 2; ++dv)
          for (int du = 0; du < 2; ++du)
            g_full[3 * (static_cast<std::size_t>(2 * v + dv) * full_w + 2 * u + du) + c] += g;
      }
}

}  // namespace

TargetL2Term::TargetL2Term(Image target) : target_(std::move(target)) {}

double TargetL2Term::image_loss(const Image& painting, double scale, std::span<double> grad_image) const {
  check_same_size(painting, target_, "target_l2");
  check_grad_size(grad_image, painting, "target_l2");
  const std::size_t n = painting.rgb.size();
  const double inv_n = 1.0 / static_cast<double>(n);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = painting.rgb[i] - target_.rgb[i];
    sum += d * d;
    if (!grad_image.empty()) grad_image[i] += scale * 2.0 * d * inv_n;
  }
  return sum * inv_n;
}

TargetStructureTerm::TargetStructureTerm(Image target, int scales) : target_(std::move(target)), scales_(scales) {
  if (scales_ < 1) throw std::invalid_argument("target_structure: scales must be at least 1");
}

double TargetStructureTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image) const {
  check_same_size(painting, target_, "target_structure");
  check_grad_size(grad_image, painting, "target_structure");
  // Scales stop where the image would be smaller than 2 px.
  int levels = 1;
  for (int w = painting.width, h = painting.height; levels < scales_ && w / 2 >= 2 && h / 2 >= 2; w /= 2, h /= 2)
    ++levels;
  const bool want_grad = !grad_image.empty();
  // Pyramids of both images (the target's could be cached; it is cheap next to the filters).
  std::vector<Image> p{painting}, t{target_};
  for (int l = 1; l < levels; ++l) {
    p.push_back(half(p.back()));
    t.push_back(half(t.back()));
  }
  double mean = 0.0;
  std::vector<std::vector<double>> grads(static_cast<std::size_t>(levels));
  for (int l = 0; l < levels; ++l) {
    if (want_grad) grads[l].assign(p[l].rgb.size(), 0.0);
    // d(loss)/d(ssim_l) = -1 / levels.
    mean += ssim_image(p[l], t[l], -scale / levels, want_grad ? std::span<double>(grads[l]) : std::span<double>());
  }
  mean /= levels;
  if (want_grad) {
    // Down the pyramid: the coarser level's gradient goes back through half().
    for (int l = levels - 1; l > 0; --l)
      half_transpose(grads[l], p[l].width, p[l].height, p[l - 1].width, grads[l - 1]);
    for (std::size_t i = 0; i < grad_image.size(); ++i) grad_image[i] += grads[0][i];
  }
  return 1.0 - mean;
}

double ssim(const Image& a, const Image& b) {
  check_same_size(a, b, "ssim");
  return ssim_image(a, b, 0.0, {});
}

double mean_l1(const Image& a, const Image& b) {
  check_same_size(a, b, "mean_l1");
  double sum = 0.0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(a.rgb[i] - b.rgb[i]);
  return sum / static_cast<double>(a.rgb.size());
}

}  // namespace sfrida
