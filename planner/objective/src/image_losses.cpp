#include "sfrida/objective/image_losses.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "sfrida/core/thread_pool.hpp"

// SSIM as in Wang, Bovik, Sheikh & Simoncelli (2004): an 11x11 Gaussian
// window (sigma 1.5), C1 = (0.01 L)^2, C2 = (0.03 L)^2 with L = 1. The window
// runs over every pixel with a mirrored border (OpenCV's BORDER_REFLECT_101,
// as in OpenCV's SSIM tutorial), so images of any size work. The backward
// pass uses the exact transpose of that bordered filter.
// docs/stroke_model.md gives the gradient.

namespace sfrida::planner {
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

/// The 11-tap Gaussian (sigma 1.5), normalised, as an 11 x 1 CV_64F column.
const cv::Mat& gauss_kernel() {
  static const cv::Mat k = [] {
    cv::Mat t(2 * kRadius + 1, 1, CV_64F);
    double sum = 0.0;
    for (int i = 0; i < 2 * kRadius + 1; ++i) {
      const double x = i - kRadius;
      t.at<double>(i) = std::exp(-x * x / (2.0 * kSigma * kSigma));
      sum += t.at<double>(i);
    }
    t /= sum;
    return t;
  }();
  return k;
}

/// An Image's pixels as a 3-channel matrix (a view, no copy).
cv::Mat as_mat(const Image& img) {
  return cv::Mat(img.height, img.width, CV_64FC3, const_cast<double*>(img.rgb.data()));
}

/// Rows per strip of the windowing: strips are the unit of parallel work. A
/// strip also reads the 5 rows either side of it: tall strips keep that small.
/// A strip is filtered as a region of the whole image (OpenCV reads the rows
/// around it from the image and applies the border only at the image's
/// edges), so every output pixel is the same sum in the same order as
/// filtering the whole image at once, whatever the strips and the threads.
constexpr int kStripRows = 128;

int strip_count(int rows) { return (rows + kStripRows - 1) / kStripRows; }

/// outs[i] = separable window of ins[i] (the 11-tap Gaussian both ways),
/// strip by strip over the pool (serially without one).
void window_strips(ThreadPool* pool, std::span<const cv::Mat* const> ins, std::span<cv::Mat* const> outs,
                   int border) {
  const cv::Mat& k = gauss_kernel();
  const int rows = ins[0]->rows, strips = strip_count(rows);
  for (std::size_t i = 0; i < ins.size(); ++i) outs[i]->create(ins[i]->rows, ins[i]->cols, CV_64FC3);
  auto task = [&](int t, int) {
    const std::size_t i = static_cast<std::size_t>(t / strips);
    const int r0 = (t % strips) * kStripRows, r1 = std::min(rows, r0 + kStripRows);
    cv::Mat dst = outs[i]->rowRange(r0, r1);
    cv::sepFilter2D(ins[i]->rowRange(r0, r1), dst, CV_64F, k, k, cv::Point(-1, -1), 0.0, border);
  };
  const int tasks = static_cast<int>(ins.size()) * strips;
  if (pool)
    pool->run(tasks, task);
  else
    for (int t = 0; t < tasks; ++t) task(t, 0);
}

/// out = G in: the window over every pixel, mirrored border.
void window(const cv::Mat& in, cv::Mat& out, ThreadPool* pool = nullptr) {
  const cv::Mat* ins[] = {&in};
  cv::Mat* outs[] = {&out};
  window_strips(pool, ins, outs, cv::BORDER_REFLECT_101);
}

/// Buffers of one pyramid level, kept in the term's workspace between calls:
/// the matrices are large and fresh allocations cost more than the arithmetic.
struct LevelWork {
  cv::Mat x, xx, xy, mx, exx, exy, t1, t2, t3, g;
  cv::Mat padded, full;
  std::vector<double> s;  ///< the SSIM map
};

/// Folds the zero-padded, filtered `full` back onto `out` = G^T g (see window_transpose).
void fold_padding(const cv::Mat& full, cv::Mat& out, int w, int h) {
  const int H = h + 2 * kRadius;
  int col[2 * kRadius];  // the padding columns, left then right
  for (int c = 0; c < kRadius; ++c) {
    col[c] = cv::borderInterpolate(c - kRadius, w, cv::BORDER_REFLECT_101);
    col[kRadius + c] = cv::borderInterpolate(w + c, w, cv::BORDER_REFLECT_101);
  }
  out.create(h, w, CV_64FC3);
  out.setTo(cv::Scalar::all(0.0));
  for (int r = 0; r < H; ++r) {
    const double* src = full.ptr<double>(r);
    double* dst = out.ptr<double>(cv::borderInterpolate(r - kRadius, h, cv::BORDER_REFLECT_101));
    // The middle columns map one to one, the padding folds back.
    for (int c = 0; c < 3 * w; ++c) dst[c] += src[3 * kRadius + c];
    for (int c = 0; c < kRadius; ++c)
      for (int ch = 0; ch < 3; ++ch) {
        dst[3 * col[c] + ch] += src[3 * c + ch];
        dst[3 * col[kRadius + c] + ch] += src[3 * (kRadius + w + c) + ch];
      }
  }
}

/// outs[i] = G^T gs[i]. G is "mirror-pad by 5, then correlate with the
/// symmetric kernel"; its transpose is "zero-pad by 5, correlate, then fold
/// the padding back onto the pixels it mirrors".
void window_transpose(std::span<const cv::Mat* const> gs, std::span<cv::Mat* const> outs, LevelWork& wk,
                      ThreadPool* pool) {
  // One at a time through the same two buffers: they stay in cache.
  for (std::size_t i = 0; i < gs.size(); ++i) {
    cv::copyMakeBorder(*gs[i], wk.padded, kRadius, kRadius, kRadius, kRadius, cv::BORDER_CONSTANT,
                       cv::Scalar::all(0.0));
    const cv::Mat* in[] = {&wk.padded};
    cv::Mat* out[] = {&wk.full};
    window_strips(pool, in, out, cv::BORDER_CONSTANT);
    fold_padding(wk.full, *outs[i], gs[i]->cols, gs[i]->rows);
  }
}

/// The target side of SSIM at one scale: y, G y and G y^2 - (G y)^2.
struct WindowStats {
  cv::Mat y, my, syy;
};

WindowStats window_stats(const cv::Mat& y) {
  WindowStats s;
  s.y = y;
  window(y, s.my);
  cv::Mat eyy;
  window(y.mul(y), eyy);
  s.syy = eyy - s.my.mul(s.my);
  return s;
}

/// The SSIM map over elements [i0, i1) into wk.s; with kGrad, `w` times its
/// derivatives with respect to G x, G x^2 and G x y replace those statistics.
template <bool kGrad>
void ssim_map(LevelWork& wk, const WindowStats& T, double w, std::size_t i0, std::size_t i1) {
  const double* __restrict my = T.my.ptr<double>();
  const double* __restrict syy = T.syy.ptr<double>();
  double* __restrict pm = wk.mx.ptr<double>();
  double* __restrict pe = wk.exx.ptr<double>();
  double* __restrict pxy = wk.exy.ptr<double>();
  double* __restrict ps = wk.s.data();
  for (std::size_t i = i0; i < i1; ++i) {
    const double m = pm[i];
    const double sxx = pe[i] - m * m;
    const double sxy = pxy[i] - m * my[i];
    const double A1 = 2.0 * m * my[i] + kC1, A2 = 2.0 * sxy + kC2;
    const double B1 = m * m + my[i] * my[i] + kC1, B2 = sxx + syy[i] + kC2;
    const double inv_b = 1.0 / (B1 * B2);
    const double S = A1 * A2 * inv_b;
    ps[i] = S;
    if constexpr (kGrad) {
      // dS/d(G x), dS/d(G x^2), dS/d(G x y), written over the statistics.
      pm[i] = w * (2.0 * my[i] * (A2 - A1) * inv_b - 2.0 * m * S * (1.0 / B1 - 1.0 / B2));
      pe[i] = w * (-S / B2);
      pxy[i] = w * (2.0 * A1 * inv_b);
    }
  }
}

/// Mean SSIM of wk.x against the target statistics, over pixels and channels.
/// With want_grad, wk.g receives `scale` * d(mean SSIM)/dx.
double ssim_level(LevelWork& wk, const WindowStats& T, double scale, bool want_grad, ThreadPool* pool) {
  const cv::Mat& x = wk.x;
  cv::multiply(x, x, wk.xx);
  cv::multiply(x, T.y, wk.xy);
  {
    const cv::Mat* ins[] = {&x, &wk.xx, &wk.xy};
    cv::Mat* outs[] = {&wk.mx, &wk.exx, &wk.exy};
    window_strips(pool, ins, outs, cv::BORDER_REFLECT_101);
  }
  const std::size_t n = x.total() * 3;
  wk.s.resize(n);
  const double w = scale / static_cast<double>(n);
  // The SSIM map (and its gradient in place of the statistics) strip by
  // strip, vectorisable; the sum afterwards in index order.
  const std::size_t row = 3 * static_cast<std::size_t>(x.cols);
  const int strips = strip_count(x.rows);
  auto task = [&](int t, int) {
    const std::size_t i0 = static_cast<std::size_t>(t) * kStripRows * row;
    const std::size_t i1 = std::min(n, i0 + kStripRows * row);
    if (want_grad)
      ssim_map<true>(wk, T, w, i0, i1);
    else
      ssim_map<false>(wk, T, w, i0, i1);
  };
  if (pool)
    pool->run(strips, task);
  else
    for (int t = 0; t < strips; ++t) task(t, 0);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += wk.s[i];
  if (want_grad) {
    const cv::Mat* gs[] = {&wk.mx, &wk.exx, &wk.exy};
    cv::Mat* outs[] = {&wk.t1, &wk.t2, &wk.t3};
    window_transpose(gs, outs, wk, pool);
    wk.g.create(x.rows, x.cols, CV_64FC3);
    const double* px = x.ptr<double>();
    const double* py = T.y.ptr<double>();
    const double *a = wk.t1.ptr<double>(), *b = wk.t2.ptr<double>(), *c = wk.t3.ptr<double>();
    double* g = wk.g.ptr<double>();
    for (std::size_t i = 0; i < n; ++i) g[i] = a[i] + 2.0 * px[i] * b[i] + py[i] * c[i];
  }
  return sum / static_cast<double>(n);
}

/// 2x2 box average (an odd last row or column is dropped).
void half(const cv::Mat& img, cv::Mat& out) {
  out.create(img.rows / 2, img.cols / 2, CV_64FC3);
  for (int v = 0; v < out.rows; ++v) {
    const double* a = img.ptr<double>(2 * v);
    const double* b = img.ptr<double>(2 * v + 1);
    double* o = out.ptr<double>(v);
    for (int u = 0; u < out.cols; ++u)
      for (int c = 0; c < 3; ++c)
        o[3 * u + c] = 0.25 * (a[6 * u + c] + a[6 * u + 3 + c] + b[6 * u + c] + b[6 * u + 3 + c]);
  }
}

/// Transpose of half(): adds g_half / 4 to each of the four source pixels.
void half_transpose(const cv::Mat& g_half, cv::Mat& g_full) {
  for (int v = 0; v < g_half.rows; ++v) {
    const double* g = g_half.ptr<double>(v);
    double* a = g_full.ptr<double>(2 * v);
    double* b = g_full.ptr<double>(2 * v + 1);
    for (int u = 0; u < g_half.cols; ++u)
      for (int c = 0; c < 3; ++c) {
        const double q = 0.25 * g[3 * u + c];
        a[6 * u + c] += q;
        a[6 * u + 3 + c] += q;
        b[6 * u + c] += q;
        b[6 * u + 3 + c] += q;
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

struct TargetStructureTerm::Cache {
  std::vector<WindowStats> levels;
};

namespace {

/// The pyramid of the painting being evaluated, level by level.
struct StructureWorkspace final : TermWorkspace {
  std::vector<LevelWork> levels;
};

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

TargetStructureTerm::TargetStructureTerm(Image target, int scales) : target_(std::move(target)), scales_(scales) {
  if (scales_ < 1) throw std::invalid_argument("target_structure: scales must be at least 1");
  if (target_.width < 1 || target_.height < 1 ||
      target_.rgb.size() != 3 * static_cast<std::size_t>(target_.width) * target_.height)
    throw std::invalid_argument("target_structure: empty or malformed target image");
  auto cache = std::make_shared<Cache>();
  cv::Mat y = as_mat(target_).clone();
  const int levels = pyramid_levels(target_.width, target_.height, scales_);
  for (int l = 0; l < levels; ++l) {
    if (l > 0) {
      cv::Mat h;
      half(y, h);
      y = h;
    }
    cache->levels.push_back(window_stats(y));
  }
  cache_ = std::move(cache);
}

std::unique_ptr<TermWorkspace> TargetStructureTerm::make_workspace() const {
  return std::make_unique<StructureWorkspace>();
}

double TargetStructureTerm::image_loss(const Image& painting, double scale, std::span<double> grad_image,
                                       TermWorkspace* workspace) const {
  check_same_size(painting, target_, "target_structure");
  check_grad_size(grad_image, painting, "target_structure");
  const auto& T = cache_->levels;
  const int levels = static_cast<int>(T.size());
  const bool want_grad = !grad_image.empty();
  std::vector<LevelWork>& work = workspace_as<StructureWorkspace>(workspace, "target_structure").levels;
  if (work.size() < T.size()) work.resize(T.size());
  work[0].x = as_mat(painting);  // a view
  for (int l = 1; l < levels; ++l) half(work[l - 1].x, work[l].x);
  double mean = 0.0;
  for (int l = 0; l < levels; ++l)  // d(loss)/d(ssim_l) = -1 / levels
    mean += ssim_level(work[l], T[l], -scale / levels, want_grad, workspace->pool());
  mean /= levels;
  work[0].x = cv::Mat();  // do not keep a view of the caller's image
  if (want_grad) {
    // Down the pyramid: each coarser level's gradient goes back through half().
    for (int l = levels - 1; l > 0; --l) half_transpose(work[l].g, work[l - 1].g);
    const double* src = work[0].g.ptr<double>();
    for (std::size_t i = 0; i < grad_image.size(); ++i) grad_image[i] += src[i];
  }
  return 1.0 - mean;
}

double ssim(const Image& a, const Image& b) {
  check_same_size(a, b, "ssim");
  LevelWork wk;
  wk.x = as_mat(a);
  return ssim_level(wk, window_stats(as_mat(b)), 0.0, false, nullptr);
}

double mean_l1(const Image& a, const Image& b) {
  check_same_size(a, b, "mean_l1");
  double sum = 0.0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(a.rgb[i] - b.rgb[i]);
  return sum / static_cast<double>(a.rgb.size());
}

}  // namespace sfrida::planner
