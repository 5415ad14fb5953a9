#include "sfrida/objective/image_losses.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "gaussian_window.hpp"
#include "sfrida/core/cpu_features.hpp"
#include "sfrida/core/lane_sum.hpp"
#include "sfrida/core/thread_pool.hpp"

// SSIM as in Wang, Bovik, Sheikh & Simoncelli (2004): an 11x11 Gaussian
// window (sigma 1.5), C1 = (0.01 L)^2, C2 = (0.03 L)^2 with L = 1. The window
// runs over every pixel with a mirrored border (OpenCV's BORDER_REFLECT_101,
// as in OpenCV's SSIM tutorial), so images of any size work. The backward
// pass uses the exact transpose of that bordered filter.
// docs/stroke_model.md gives the gradient.

namespace sfrida::planner {
namespace {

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

constexpr int kChannels = 3;

/// Channel c of an image as a plane (CV_64F).
void channel_plane(const Image& img, int c, cv::Mat& out) {
  out.create(img.height, img.width, CV_64F);
  double* o = out.ptr<double>();
  const std::size_t n = static_cast<std::size_t>(img.width) * img.height;
  for (std::size_t i = 0; i < n; ++i) o[i] = img.rgb[kChannels * i + static_cast<std::size_t>(c)];
}

/// A plane's values (a continuous CV_64F matrix).
std::span<const double> values(const cv::Mat& m) { return {m.ptr<double>(), m.total()}; }
std::span<double> values(cv::Mat& m) { return {m.ptr<double>(), m.total()}; }

/// out = G in: the window over every pixel, mirrored border.
void window(const detail::GaussianWindow& G, const cv::Mat& in, cv::Mat& out, std::vector<double>& scratch) {
  out.create(in.rows, in.cols, CV_64F);
  G.apply(values(in), values(out), scratch);
}

/// out = G^T g.
void window_transpose(const detail::GaussianWindow& G, const cv::Mat& g, cv::Mat& out, std::vector<double>& scratch) {
  out.create(g.rows, g.cols, CV_64F);
  G.apply_transpose(values(g), values(out), scratch);
}

/// Buffers of one plane (one channel at one pyramid level), kept in the
/// term's workspace between calls: fresh allocations cost more than the
/// arithmetic.
struct LevelWork {
  cv::Mat x, xx, xy, mx, exx, exy, t1, t2, t3, g;
  std::vector<double> s;        ///< the SSIM map
  std::vector<double> scratch;  ///< the window's pass between its axes
};

/// The target side of SSIM in one plane: y, G y and G y^2 - (G y)^2.
struct WindowStats {
  cv::Mat y, my, syy;
};

WindowStats window_stats(const detail::GaussianWindow& G, const cv::Mat& y) {
  WindowStats s;
  s.y = y;
  std::vector<double> scratch;
  window(G, y, s.my, scratch);
  cv::Mat eyy;
  window(G, y.mul(y), eyy, scratch);
  s.syy = eyy - s.my.mul(s.my);
  return s;
}

/// The SSIM map over n elements into ps; with kGrad, `w` times its
/// derivatives with respect to G x, G x^2 and G x y replace those statistics
/// (pm, pe, pxy). One division per element.
template <bool kGrad>
[[gnu::always_inline]] inline void ssim_map_body(const double* __restrict my, const double* __restrict syy,
                                                 double* __restrict pm, double* __restrict pe,
                                                 double* __restrict pxy, double* __restrict ps, std::size_t n,
                                                 double w) {
  for (std::size_t i = 0; i < n; ++i) {
    const double m = pm[i];
    const double sxx = pe[i] - m * m;
    const double sxy = pxy[i] - m * my[i];
    const double A1 = 2.0 * m * my[i] + kC1, A2 = 2.0 * sxy + kC2;
    const double B1 = m * m + my[i] * my[i] + kC1, B2 = sxx + syy[i] + kC2;
    const double inv_b = 1.0 / (B1 * B2);
    const double S = A1 * A2 * inv_b;
    ps[i] = S;
    if constexpr (kGrad) {
      const double inv_b1 = B2 * inv_b, inv_b2 = B1 * inv_b;
      // dS/d(G x), dS/d(G x^2), dS/d(G x y), written over the statistics.
      pm[i] = w * (2.0 * my[i] * (A2 - A1) * inv_b - 2.0 * m * S * (inv_b1 - inv_b2));
      pe[i] = w * (-S * inv_b2);
      pxy[i] = w * (2.0 * A1 * inv_b);
    }
  }
}

template <bool kGrad>
void ssim_map_plain(const double* my, const double* syy, double* pm, double* pe, double* pxy, double* ps,
                    std::size_t n, double w) {
  ssim_map_body<kGrad>(my, syy, pm, pe, pxy, ps, n, w);
}

template <bool kGrad>
[[gnu::target("avx2")]] void ssim_map_avx2(const double* my, const double* syy, double* pm, double* pe, double* pxy,
                                           double* ps, std::size_t n, double w) {
  ssim_map_body<kGrad>(my, syy, pm, pe, pxy, ps, n, w);
}

/// The SSIM map of a plane, summed; with kGrad, `w` times its derivatives
/// with respect to G x, G x^2 and G x y replace those statistics in wk.
template <bool kGrad>
double ssim_map(LevelWork& wk, const WindowStats& T, double w) {
  const std::size_t n = wk.x.total();
  wk.s.resize(n);
  auto* run = cpu_has_avx2() ? &ssim_map_avx2<kGrad> : &ssim_map_plain<kGrad>;
  run(T.my.ptr<double>(), T.syy.ptr<double>(), wk.mx.ptr<double>(), wk.exx.ptr<double>(), wk.exy.ptr<double>(),
      wk.s.data(), n, w);
  return lane_sum(wk.s);
}

/// The sum of the SSIM map of the plane wk.x against the target statistics.
/// With want_grad, wk.g receives `w` * d(sum)/dx.
double ssim_plane(const detail::GaussianWindow& G, LevelWork& wk, const WindowStats& T, double w, bool want_grad) {
  const cv::Mat& x = wk.x;
  cv::multiply(x, x, wk.xx);
  cv::multiply(x, T.y, wk.xy);
  window(G, x, wk.mx, wk.scratch);
  window(G, wk.xx, wk.exx, wk.scratch);
  window(G, wk.xy, wk.exy, wk.scratch);
  if (!want_grad) return ssim_map<false>(wk, T, w);
  const double sum = ssim_map<true>(wk, T, w);
  window_transpose(G, wk.mx, wk.t1, wk.scratch);
  window_transpose(G, wk.exx, wk.t2, wk.scratch);
  window_transpose(G, wk.exy, wk.t3, wk.scratch);
  wk.g.create(x.rows, x.cols, CV_64F);
  const double* px = x.ptr<double>();
  const double* py = T.y.ptr<double>();
  const double *a = wk.t1.ptr<double>(), *b = wk.t2.ptr<double>(), *c = wk.t3.ptr<double>();
  double* g = wk.g.ptr<double>();
  const std::size_t n = x.total();
  for (std::size_t i = 0; i < n; ++i) g[i] = a[i] + 2.0 * px[i] * b[i] + py[i] * c[i];
  return sum;
}

/// 2x2 box average of a plane (an odd last row or column is dropped).
void half(const cv::Mat& img, cv::Mat& out) {
  out.create(img.rows / 2, img.cols / 2, CV_64F);
  for (int v = 0; v < out.rows; ++v) {
    const double* a = img.ptr<double>(2 * v);
    const double* b = img.ptr<double>(2 * v + 1);
    double* o = out.ptr<double>(v);
    for (int u = 0; u < out.cols; ++u) o[u] = 0.25 * (a[2 * u] + a[2 * u + 1] + b[2 * u] + b[2 * u + 1]);
  }
}

/// half() of channel c of an image, read from the image itself.
void half_of_channel(const Image& img, int c, cv::Mat& out) {
  out.create(img.height / 2, img.width / 2, CV_64F);
  const auto at = [&](int u, int v) {
    return img.rgb[kChannels * (static_cast<std::size_t>(v) * img.width + u) + static_cast<std::size_t>(c)];
  };
  for (int v = 0; v < out.rows; ++v) {
    double* o = out.ptr<double>(v);
    for (int u = 0; u < out.cols; ++u)
      o[u] = 0.25 * (at(2 * u, 2 * v) + at(2 * u + 1, 2 * v) + at(2 * u, 2 * v + 1) + at(2 * u + 1, 2 * v + 1));
  }
}

/// Transpose of half(): adds g_half / 4 to each of the four source pixels.
void half_transpose(const cv::Mat& g_half, cv::Mat& g_full) {
  for (int v = 0; v < g_half.rows; ++v) {
    const double* g = g_half.ptr<double>(v);
    double* a = g_full.ptr<double>(2 * v);
    double* b = g_full.ptr<double>(2 * v + 1);
    for (int u = 0; u < g_half.cols; ++u) {
      const double q = 0.25 * g[u];
      a[2 * u] += q;
      a[2 * u + 1] += q;
      b[2 * u] += q;
      b[2 * u + 1] += q;
    }
  }
}

/// Levels of the pyramid: down to where an image would be under 2 px.
int pyramid_levels(int width, int height, int scales) {
  int levels = 1;
  for (int w = width, h = height; levels < scales && w / 2 >= 2 && h / 2 >= 2; w /= 2, h /= 2) ++levels;
  return levels;
}

}  // namespace

TargetL2Term::TargetL2Term(Image target) : target_(std::move(target)) {}

double TargetL2Term::image_loss(const Image& painting, double scale, std::span<double> grad_image,
                                TermWorkspace* /*workspace: none*/) const {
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

struct TargetStructureTerm::Cache {
  struct Level {
    detail::GaussianWindow window;                ///< for the level's size
    std::array<WindowStats, kChannels> channels;  ///< the target's
  };
  std::vector<Level> levels;
};

namespace {

/// The pyramid of the painting being evaluated, one plane per level and channel.
struct StructureWorkspace final : TermWorkspace {
  std::vector<std::array<LevelWork, kChannels>> levels;
};

}  // namespace

TargetStructureTerm::TargetStructureTerm(Image target, int scales) : target_(std::move(target)), scales_(scales) {
  if (scales_ < 1) throw std::invalid_argument("target_structure: scales must be at least 1");
  if (target_.width < 1 || target_.height < 1 ||
      target_.rgb.size() != 3 * static_cast<std::size_t>(target_.width) * target_.height)
    throw std::invalid_argument("target_structure: empty or malformed target image");
  auto cache = std::make_shared<Cache>();
  const int levels = pyramid_levels(target_.width, target_.height, scales_);
  cache->levels.resize(static_cast<std::size_t>(levels));
  for (int l = 0, w = target_.width, h = target_.height; l < levels; ++l, w /= 2, h /= 2)
    cache->levels[static_cast<std::size_t>(l)].window = detail::GaussianWindow(w, h);
  for (int c = 0; c < kChannels; ++c) {
    cv::Mat y;
    channel_plane(target_, c, y);
    for (int l = 0; l < levels; ++l) {
      if (l > 0) {
        cv::Mat h;
        half(y, h);
        y = h;
      }
      auto& level = cache->levels[static_cast<std::size_t>(l)];
      level.channels[static_cast<std::size_t>(c)] = window_stats(level.window, y);
    }
  }
  cache_ = std::move(cache);
}

std::unique_ptr<TermWorkspace> TargetStructureTerm::make_workspace() const {
  return std::make_unique<StructureWorkspace>();
}

// The work is split by channel (SSIM is computed per channel) and by scale:
// a task is the finest level of one channel, or all the coarser levels of
// one channel (together about a third of the finest's work). The six tasks
// share nothing but the painting, each is one thread's from start to end,
// and the sums are combined in a fixed order afterwards, so the result does
// not depend on the threads.
double TargetStructureTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image,
                                       TermWorkspace* workspace) const {
  check_same_size(painting, target_, "target_structure");
  check_grad_size(grad_image, painting, "target_structure");
  const auto& T = cache_->levels;
  const int levels = static_cast<int>(T.size());
  const bool want_grad = !grad_image.empty();
  auto& work = workspace_as<StructureWorkspace>(workspace, "target_structure").levels;
  if (work.size() < T.size()) work.resize(T.size());
  // sums[l][c]: the SSIM map of level l, channel c, summed.
  std::vector<std::array<double, kChannels>> sums(T.size());
  // d(loss)/d(S) at one element of level l: -1 / levels for the level's
  // mean, over its pixels and channels.
  auto weight = [&](int l) {
    const cv::Mat& y = T[static_cast<std::size_t>(l)].channels[0].y;
    return -scale / levels / static_cast<double>(kChannels * y.total());
  };
  auto task = [&](int t, int) {
    const int c = t % kChannels;
    const auto ci = static_cast<std::size_t>(c);
    const bool finest = t < kChannels;
    const int l0 = finest ? 0 : 1, l1 = finest ? 1 : levels;
    for (int l = l0; l < l1; ++l) {
      LevelWork& wk = work[static_cast<std::size_t>(l)][ci];
      if (l == 0)
        channel_plane(painting, c, wk.x);
      else if (l == 1)
        half_of_channel(painting, c, wk.x);  // not from level 0: its task may be running
      else
        half(work[static_cast<std::size_t>(l - 1)][ci].x, wk.x);
      const auto& level = T[static_cast<std::size_t>(l)];
      sums[static_cast<std::size_t>(l)][ci] = ssim_plane(level.window, wk, level.channels[ci], weight(l), want_grad);
    }
    // Down this task's part of the pyramid: each coarser level's gradient
    // goes back through half().
    if (want_grad)
      for (int l = l1 - 1; l > l0; --l)
        half_transpose(work[static_cast<std::size_t>(l)][ci].g, work[static_cast<std::size_t>(l - 1)][ci].g);
  };
  const int tasks = levels > 1 ? 2 * kChannels : kChannels;
  if (ThreadPool* pool = workspace->pool())
    pool->run(tasks, task);
  else
    for (int t = 0; t < tasks; ++t) task(t, 0);
  double mean = 0.0;
  for (int l = 0; l < levels; ++l) {
    double level_sum = 0.0;
    for (int c = 0; c < kChannels; ++c) level_sum += sums[static_cast<std::size_t>(l)][static_cast<std::size_t>(c)];
    mean += level_sum / static_cast<double>(kChannels * T[static_cast<std::size_t>(l)].channels[0].y.total());
  }
  mean /= levels;
  if (want_grad)
    for (int c = 0; c < kChannels; ++c) {
      const auto ci = static_cast<std::size_t>(c);
      cv::Mat& g0 = work[0][ci].g;
      if (levels > 1) half_transpose(work[1][ci].g, g0);
      const double* src = g0.ptr<double>();
      const std::size_t n = g0.total();
      for (std::size_t i = 0; i < n; ++i) grad_image[kChannels * i + ci] += src[i];
    }
  return 1.0 - mean;
}

double ssim(const Image& a, const Image& b) {
  check_same_size(a, b, "ssim");
  const detail::GaussianWindow G(a.width, a.height);
  LevelWork wk;
  double sum = 0.0;
  for (int c = 0; c < kChannels; ++c) {
    cv::Mat y;
    channel_plane(b, c, y);
    channel_plane(a, c, wk.x);
    sum += ssim_plane(G, wk, window_stats(G, y), 0.0, false);
  }
  return sum / static_cast<double>(a.rgb.size());
}

double mean_l1(const Image& a, const Image& b) {
  check_same_size(a, b, "mean_l1");
  double sum = 0.0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(a.rgb[i] - b.rgb[i]);
  return sum / static_cast<double>(a.rgb.size());
}

}  // namespace sfrida::planner
