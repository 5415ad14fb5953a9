#include "sfrida/planner/sketch_term.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "image_filters.hpp"
#include "sfrida/planner/lab_image.hpp"

namespace sfrida {
namespace {

constexpr double kSigma = 1.0;
constexpr double kEdgeK = 0.05;

struct EdgePass {
  detail::Map gx, gy, e;
};

EdgePass edges(const LabImage& lab) {
  detail::Map y(lab.L.size());
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = lab.L[i] / 100.0;
  const detail::Map b = detail::blur(y, lab.width, lab.height, kSigma);
  EdgePass p{detail::diff_x(b, lab.width, lab.height), detail::diff_y(b, lab.width, lab.height), {}};
  p.e.resize(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double g2 = p.gx[i] * p.gx[i] + p.gy[i] * p.gy[i];
    p.e[i] = g2 / (g2 + kEdgeK * kEdgeK);
  }
  return p;
}

std::vector<char> binarise_dilate(const std::vector<double>& e, int w, int h, int r) {
  std::vector<char> out(e.size(), 0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (e[static_cast<std::size_t>(v) * w + u] <= 0.5) continue;
      for (int dv = -r; dv <= r; ++dv)
        for (int du = -r; du <= r; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu >= 0 && uu < w && vv >= 0 && vv < h) out[static_cast<std::size_t>(vv) * w + uu] = 1;
        }
    }
  return out;
}

}  // namespace

std::vector<double> soft_edge_map(const Image& image) { return edges(to_lab_image(image)).e; }

double edge_f1(const Image& painting, const Image& sketch, int tolerance_px) {
  if (painting.width != sketch.width || painting.height != sketch.height)
    throw std::invalid_argument("edge_f1: sizes differ");
  const int w = painting.width, h = painting.height;
  const auto ep = soft_edge_map(painting), es = soft_edge_map(sketch);
  const auto dp = binarise_dilate(ep, w, h, tolerance_px), ds = binarise_dilate(es, w, h, tolerance_px);
  double p_hit = 0, p_all = 0, s_hit = 0, s_all = 0;
  for (std::size_t i = 0; i < ep.size(); ++i) {
    if (ep[i] > 0.5) {
      ++p_all;
      p_hit += ds[i];
    }
    if (es[i] > 0.5) {
      ++s_all;
      s_hit += dp[i];
    }
  }
  const double precision = p_all > 0 ? p_hit / p_all : 0.0, recall = s_all > 0 ? s_hit / s_all : 0.0;
  return precision + recall > 0 ? 2.0 * precision * recall / (precision + recall) : 0.0;
}

SketchTerm::SketchTerm(const Image& sketch)
    : width_(sketch.width), height_(sketch.height), target_(soft_edge_map(sketch)) {}

double SketchTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image) const {
  if (painting.width != width_ || painting.height != height_)
    throw std::invalid_argument("SketchTerm: painting size differs from the sketch");
  const auto lab_ptr = to_lab_image_shared(painting);
  const LabImage& lab = *lab_ptr;
  const EdgePass p = edges(lab);
  const std::size_t n = p.e.size();
  double loss = 0.0;
  detail::Map dgx(n), dgy(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = p.e[i] - target_[i];
    loss += d * d;
    const double g2 = p.gx[i] * p.gx[i] + p.gy[i] * p.gy[i];
    const double k2 = kEdgeK * kEdgeK;
    const double de_dg2 = k2 / ((g2 + k2) * (g2 + k2));
    const double dl = 2.0 * d / static_cast<double>(n) * de_dg2;
    dgx[i] = dl * 2.0 * p.gx[i];
    dgy[i] = dl * 2.0 * p.gy[i];
  }
  detail::Map db = detail::diff_x_backward(dgx, width_, height_);
  const detail::Map dby = detail::diff_y_backward(dgy, width_, height_);
  for (std::size_t i = 0; i < n; ++i) db[i] += dby[i];
  detail::Map dL = detail::blur_backward(db, width_, height_, kSigma);
  for (double& v : dL) v /= 100.0;
  lab_backward(lab, dL, {}, {}, scale, grad_image);
  return loss / static_cast<double>(n);
}

}  // namespace sfrida
