#include "sfrida/guidance/sketch_term.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "guidance_buffers.hpp"
#include "sfrida/guidance/lab_image.hpp"

namespace sfrida::planner {
namespace {

constexpr double kEdgeK = 0.05;

// The forward pass on a lightness map L: blurred map b, its central
// differences gx, gy and the soft edge map e, into `p`.
void edges(const std::vector<double>& L, int w, int h, detail::EdgePass& p, detail::BlurBuffers& blur) {
  const std::size_t n = L.size();
  p.y.resize(n);
  p.b.resize(n);
  p.gx.assign(n, 0.0);
  p.gy.assign(n, 0.0);
  p.e.resize(n);
  for (std::size_t i = 0; i < n; ++i) p.y[i] = L[i] / 100.0;
  detail::blur_sigma1(p.y, p.b, w, h, false, blur);
  const double k2 = kEdgeK * kEdgeK;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      // Central differences, zero on the border column / row.
      if (u > 0 && u + 1 < w) p.gx[i] = 0.5 * (p.b[i + 1] - p.b[i - 1]);
      if (v > 0 && v + 1 < h) p.gy[i] = 0.5 * (p.b[i + w] - p.b[i - w]);
      const double g2 = p.gx[i] * p.gx[i] + p.gy[i] * p.gy[i];
      p.e[i] = g2 / (g2 + k2);
    }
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

std::vector<double> soft_edge_map(const Image& image) {
  detail::EdgePass p;
  detail::BlurBuffers blur;
  edges(to_lab_image(image).L, image.width, image.height, p, blur);
  return p.e;
}

namespace {
// The edge map the term compares: on the analysis frame.
std::vector<double> frame_edge_map(const Image& image) {
  GuidanceWorkspace workspace;
  detail::GuidanceBuffers& b = workspace.buffers();
  const LabImage& lab = detail::analysis_frame(image, b).lab;
  edges(lab.L, lab.width, lab.height, b.edges, b.blur);
  return b.edges.e;
}
}  // namespace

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
    : width_(sketch.width), height_(sketch.height), target_(frame_edge_map(sketch)) {}

std::unique_ptr<TermWorkspace> SketchTerm::make_workspace() const { return std::make_unique<GuidanceWorkspace>(); }

double SketchTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image,
                              TermWorkspace* workspace) const {
  if (painting.width != width_ || painting.height != height_)
    throw std::invalid_argument("SketchTerm: painting size differs from the sketch");
  detail::GuidanceBuffers& buffers = workspace_as<GuidanceWorkspace>(workspace, "sketch").buffers();
  // Compared on the analysis frame, as the sketch's own map (docs/guidance.md, "Speed").
  const LabImage& lab = detail::analysis_frame(painting, buffers).lab;
  detail::EdgePass& p = buffers.edges;
  const int w = lab.width, h = lab.height;
  edges(lab.L, w, h, p, buffers.blur);
  const std::size_t n = p.e.size();
  const double k2 = kEdgeK * kEdgeK;
  double loss = 0.0;
  // Reuse the pass's buffers: gx, gy become d(loss)/d(gx), d(loss)/d(gy).
  for (std::size_t i = 0; i < n; ++i) {
    const double d = p.e[i] - target_[i];
    loss += d * d;
    const double g2 = p.gx[i] * p.gx[i] + p.gy[i] * p.gy[i];
    const double de_dg2 = k2 / ((g2 + k2) * (g2 + k2));
    const double dl = 2.0 * d / static_cast<double>(n) * de_dg2;
    p.gx[i] *= dl * 2.0;
    p.gy[i] *= dl * 2.0;
  }
  if (scale == 0.0) return loss / static_cast<double>(n);
  // Transpose of the central differences (d(loss)/d(gx) is zero on the border).
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      double s = 0.0;
      if (u > 0) s += 0.5 * p.gx[i - 1];
      if (u + 1 < w) s -= 0.5 * p.gx[i + 1];
      if (v > 0) s += 0.5 * p.gy[i - w];
      if (v + 1 < h) s -= 0.5 * p.gy[i + w];
      p.b[i] = s;
    }
  detail::blur_sigma1(p.b, p.y, w, h, true, buffers.blur);
  for (double& v : p.y) v /= 100.0;
  detail::spread_frame_gradient(buffers, p.y, {}, {}, scale, grad_image);
  return loss / static_cast<double>(n);
}

}  // namespace sfrida::planner
