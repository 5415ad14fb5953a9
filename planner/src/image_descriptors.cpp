#include "sfrida/planner/image_descriptors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace sfrida {
namespace {

constexpr double kChromaEps = 1e-4;  // keeps C* differentiable at grey
constexpr double kGradEps = 1e-2;    // L*^2 units; smooths |grad| at flat regions
constexpr double kHueKappa = 2.5;    // von Mises concentration of the hue memberships
constexpr double kChromaHalf = 20.0; // chroma at which a hue counts half
// Hue angles in the a*b* plane [deg] of the prototype colours (sRGB red,
// orange-yellow, green, blue, purple measured in CIELAB).
constexpr std::array<double, 5> kHueDeg = {35.0, 90.0, 145.0, 275.0, 330.0};
constexpr int kFirstHue = static_cast<int>(Descriptor::hue_red);

int block_size(int width) { return std::max(1, static_cast<int>(std::lround(width / 16.0))); }

struct Gradients {
  std::vector<double> gx, gy;  // forward differences, zero on the last column/row
};

Gradients gradients(const LabImage& lab) {
  const int w = lab.width, h = lab.height;
  Gradients g{std::vector<double>(lab.pixels(), 0.0), std::vector<double>(lab.pixels(), 0.0)};
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (u + 1 < w) g.gx[i] = lab.L[i + 1] - lab.L[i];
      if (v + 1 < h) g.gy[i] = lab.L[i + w] - lab.L[i];
    }
  return g;
}

}  // namespace

std::string_view descriptor_name(Descriptor d) {
  static constexpr std::array<std::string_view, kDescriptorCount> names = {
      "mean_lightness", "lightness_std", "mean_chroma", "mean_a",    "mean_b",    "edge_density", "coarse_contrast",
      "diagonality",    "hue_red",       "hue_yellow",  "hue_green", "hue_blue",  "hue_purple"};
  return names[static_cast<int>(d)];
}

ImageDescriptors compute_descriptors(const Image& image) { return compute_descriptors(*to_lab_image_shared(image)); }

namespace {
ImageDescriptors compute_uncached(const LabImage& lab);
}

ImageDescriptors compute_descriptors(const LabImage& lab) {
  // Several terms read the descriptors of the same conversion (forward and
  // backward): keep the last result on this thread, keyed by the conversion.
  thread_local std::uint64_t cached_id = 0;
  thread_local ImageDescriptors cached;
  if (lab.id != 0 && lab.id == cached_id) return cached;
  cached = compute_uncached(lab);
  cached_id = lab.id;
  return cached;
}

namespace {
ImageDescriptors compute_uncached(const LabImage& lab) {
  ImageDescriptors out;
  auto& d = out.values;
  const std::size_t n = lab.pixels();
  const double inv_n = 1.0 / static_cast<double>(n);
  double sl = 0.0, sll = 0.0, sc = 0.0, sa = 0.0, sb = 0.0;
  std::array<double, 5> hue{};
  std::array<std::array<double, 2>, 5> axis{};
  for (int k = 0; k < 5; ++k)
    axis[k] = {std::cos(kHueDeg[k] * std::numbers::pi / 180.0), std::sin(kHueDeg[k] * std::numbers::pi / 180.0)};
  for (std::size_t i = 0; i < n; ++i) {
    const double L = lab.L[i], a = lab.a[i], b = lab.b[i];
    sl += L;
    sll += L * L;
    const double C = std::sqrt(a * a + b * b + kChromaEps);
    sc += C;
    sa += a;
    sb += b;
    const double sat = C / (C + kChromaHalf);
    for (int k = 0; k < 5; ++k) {
      const double cosine = (a * axis[k][0] + b * axis[k][1]) / C;
      hue[k] += sat * std::exp(kHueKappa * (cosine - 1.0));
    }
  }
  const double mean_l = sl * inv_n;
  d[static_cast<int>(Descriptor::mean_lightness)] = mean_l;
  d[static_cast<int>(Descriptor::lightness_std)] = std::sqrt(std::max(0.0, sll * inv_n - mean_l * mean_l) + 1e-6);
  d[static_cast<int>(Descriptor::mean_chroma)] = sc * inv_n;
  d[static_cast<int>(Descriptor::mean_a)] = sa * inv_n;
  d[static_cast<int>(Descriptor::mean_b)] = sb * inv_n;
  for (int k = 0; k < 5; ++k) d[kFirstHue + k] = hue[k] * inv_n;

  const Gradients g = gradients(lab);
  double tv = 0.0, sp = 0.0, sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double g2 = g.gx[i] * g.gx[i] + g.gy[i] * g.gy[i] + kGradEps;
    tv += std::sqrt(g2);
    sp += 4.0 * g.gx[i] * g.gx[i] * g.gy[i] * g.gy[i] / g2;
    sq += g2;
  }
  d[static_cast<int>(Descriptor::edge_density)] = tv * inv_n * lab.width / 256.0;
  d[static_cast<int>(Descriptor::diagonality)] = sp / sq;

  const int bs = block_size(lab.width);
  const int bw = std::max(1, lab.width / bs), bh = std::max(1, lab.height / bs);
  double bm = 0.0, bmm = 0.0;
  for (int by = 0; by < bh; ++by)
    for (int bx = 0; bx < bw; ++bx) {
      double s = 0.0;
      int cnt = 0;
      for (int v = by * bs; v < std::min(lab.height, (by + 1) * bs); ++v)
        for (int u = bx * bs; u < std::min(lab.width, (bx + 1) * bs); ++u, ++cnt)
          s += lab.L[static_cast<std::size_t>(v) * lab.width + u];
      const double m = s / cnt;
      bm += m;
      bmm += m * m;
    }
  const double nb = static_cast<double>(bw) * bh;
  bm /= nb;
  d[static_cast<int>(Descriptor::coarse_contrast)] = std::sqrt(std::max(0.0, bmm / nb - bm * bm) + 1e-6);
  return out;
}
}  // namespace

void descriptors_backward(const LabImage& lab, std::span<const double, kDescriptorCount> dv, double scale,
                          std::span<double> grad_rgb) {
  const std::size_t n = lab.pixels();
  const double inv_n = 1.0 / static_cast<double>(n);
  const ImageDescriptors fwd = compute_descriptors(lab);
  const auto at = [&](Descriptor x) { return dv[static_cast<int>(x)]; };
  std::vector<double> dL(n, 0.0), da(n, 0.0), db(n, 0.0);

  const double mean_l = fwd[Descriptor::mean_lightness];
  const double std_l = fwd[Descriptor::lightness_std];
  std::array<std::array<double, 2>, 5> axis{};
  for (int k = 0; k < 5; ++k)
    axis[k] = {std::cos(kHueDeg[k] * std::numbers::pi / 180.0), std::sin(kHueDeg[k] * std::numbers::pi / 180.0)};
  for (std::size_t i = 0; i < n; ++i) {
    const double L = lab.L[i], a = lab.a[i], b = lab.b[i];
    dL[i] += at(Descriptor::mean_lightness) * inv_n + at(Descriptor::lightness_std) * (L - mean_l) * inv_n / std_l;
    const double C = std::sqrt(a * a + b * b + kChromaEps);
    const double dCa = a / C, dCb = b / C;
    da[i] += at(Descriptor::mean_chroma) * inv_n * dCa + at(Descriptor::mean_a) * inv_n;
    db[i] += at(Descriptor::mean_chroma) * inv_n * dCb + at(Descriptor::mean_b) * inv_n;
    const double sat = C / (C + kChromaHalf);
    const double dsat = kChromaHalf / ((C + kChromaHalf) * (C + kChromaHalf));
    for (int k = 0; k < 5; ++k) {
      const double w = dv[kFirstHue + k] * inv_n;
      if (w == 0.0) continue;
      const double dot = a * axis[k][0] + b * axis[k][1];
      const double cosine = dot / C;
      const double e = std::exp(kHueKappa * (cosine - 1.0));
      const double dcos_a = axis[k][0] / C - dot * dCa / (C * C);
      const double dcos_b = axis[k][1] / C - dot * dCb / (C * C);
      da[i] += w * (dsat * dCa * e + sat * e * kHueKappa * dcos_a);
      db[i] += w * (dsat * dCb * e + sat * e * kHueKappa * dcos_b);
    }
  }

  // Edge density and diagonality through the forward differences.
  const double w_edge = at(Descriptor::edge_density), w_diag = at(Descriptor::diagonality);
  if (w_edge != 0.0 || w_diag != 0.0) {
    const Gradients g = gradients(lab);
    double sp = 0.0, sq = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double g2 = g.gx[i] * g.gx[i] + g.gy[i] * g.gy[i] + kGradEps;
      sp += 4.0 * g.gx[i] * g.gx[i] * g.gy[i] * g.gy[i] / g2;
      sq += g2;
    }
    const double edge_scale = inv_n * lab.width / 256.0;
    const int w = lab.width;
    for (std::size_t i = 0; i < n; ++i) {
      const double gx = g.gx[i], gy = g.gy[i];
      const double g2 = gx * gx + gy * gy + kGradEps;
      const double gm = std::sqrt(g2);
      // P = 4 gx^2 gy^2 / g2, D = sum P / sum Q with Q = g2.
      const double dP_dgx = 8.0 * gx * gy * gy / g2 - 8.0 * gx * gx * gx * gy * gy / (g2 * g2);
      const double dP_dgy = 8.0 * gy * gx * gx / g2 - 8.0 * gy * gy * gy * gx * gx / (g2 * g2);
      const double dgx = w_edge * edge_scale * gx / gm + w_diag * (dP_dgx / sq - sp * 2.0 * gx / (sq * sq));
      const double dgy = w_edge * edge_scale * gy / gm + w_diag * (dP_dgy / sq - sp * 2.0 * gy / (sq * sq));
      const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
      if (u + 1 < w) {
        dL[i + 1] += dgx;
        dL[i] -= dgx;
      }
      if (v + 1 < lab.height) {
        dL[i + w] += dgy;
        dL[i] -= dgy;
      }
    }
  }

  const double w_coarse = at(Descriptor::coarse_contrast);
  if (w_coarse != 0.0) {
    const int bs = block_size(lab.width);
    const int bw = std::max(1, lab.width / bs), bh = std::max(1, lab.height / bs);
    const double nb = static_cast<double>(bw) * bh;
    std::vector<double> means(static_cast<std::size_t>(bw) * bh);
    std::vector<int> counts(means.size());
    double bm = 0.0;
    for (int by = 0; by < bh; ++by)
      for (int bx = 0; bx < bw; ++bx) {
        double s = 0.0;
        int cnt = 0;
        for (int v = by * bs; v < std::min(lab.height, (by + 1) * bs); ++v)
          for (int u = bx * bs; u < std::min(lab.width, (bx + 1) * bs); ++u, ++cnt)
            s += lab.L[static_cast<std::size_t>(v) * lab.width + u];
        means[static_cast<std::size_t>(by) * bw + bx] = s / cnt;
        counts[static_cast<std::size_t>(by) * bw + bx] = cnt;
        bm += s / cnt;
      }
    bm /= nb;
    const double sd = fwd[Descriptor::coarse_contrast];
    for (int by = 0; by < bh; ++by)
      for (int bx = 0; bx < bw; ++bx) {
        const std::size_t k = static_cast<std::size_t>(by) * bw + bx;
        const double dm = w_coarse * (means[k] - bm) / (nb * sd) / counts[k];
        for (int v = by * bs; v < std::min(lab.height, (by + 1) * bs); ++v)
          for (int u = bx * bs; u < std::min(lab.width, (bx + 1) * bs); ++u)
            dL[static_cast<std::size_t>(v) * lab.width + u] += dm;
      }
  }
  lab_backward(lab, dL, da, db, scale, grad_rgb);
}

}  // namespace sfrida
