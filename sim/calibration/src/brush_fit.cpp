#include "sfrida/calibration/brush_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>

#include <Eigen/Dense>

#include "sfrida/core/error.hpp"
#include "sfrida/objective/image_losses.hpp"
#include "sfrida/stroke/render.hpp"
#include "sfrida/stroke/stroke.hpp"

namespace sfrida::sim {
namespace {

constexpr int kParams = 18;
/// The first kParamsV2 of kInfo are brush_model v2's; the rest came with v3.
constexpr int kParamsV2 = 13;

int fitted_params(int model_version) {
  if (model_version == 2) return kParamsV2;
  if (model_version == 3) return kParams;
  throw InputError("calibrate", "model version", std::to_string(model_version) + ": must be 2 or 3");
}

/// One fitted parameter: its field, its range (brush_model.json's) and a
/// typical step that makes the parameters comparable.
struct ParamInfo {
  double planner::BrushModel::*field;
  double lo, hi, scale;
};

const std::array<ParamInfo, kParams> kInfo{{
    {&planner::BrushModel::width_min, 1e-4, 0.05, 5e-4},
    {&planner::BrushModel::width_max, 1e-4, 0.05, 5e-4},
    {&planner::BrushModel::width_gamma, 0.2, 5.0, 0.1},
    {&planner::BrushModel::edge_softness, 1e-5, 0.01, 1e-4},
    {&planner::BrushModel::opacity, 0.01, 1.0, 0.05},
    {&planner::BrushModel::depletion, 0.0, 100.0, 2.0},
    {&planner::BrushModel::length_gain, 0.2, 5.0, 0.05},
    {&planner::BrushModel::length_offset, -0.05, 0.05, 5e-4},
    {&planner::BrushModel::bend_gain, -5.0, 5.0, 0.1},
    {&planner::BrushModel::start_offset, -0.02, 0.02, 5e-4},
    {&planner::BrushModel::start_depth, 0.0, 1.0, 0.05},
    {&planner::BrushModel::end_depth, 0.0, 1.0, 0.05},
    {&planner::BrushModel::depth_lead, -0.02, 0.02, 5e-4},
    {&planner::BrushModel::touchdown_width, 0.0, 2.0, 0.05},
    {&planner::BrushModel::touchdown_length, 5e-4, 0.03, 5e-4},
    {&planner::BrushModel::liftoff_width, 0.0, 2.0, 0.05},
    {&planner::BrushModel::liftoff_length, 5e-4, 0.03, 5e-4},
    {&planner::BrushModel::trail_length, -0.03, 0.03, 5e-4},
}};

using Vec = Eigen::Matrix<double, kParams, 1>;

Vec params_of(const planner::BrushModel& m) {
  Vec p;
  for (int i = 0; i < kParams; ++i) p[i] = m.*(kInfo[static_cast<std::size_t>(i)].field);
  return p;
}

planner::BrushModel model_of(const planner::BrushModel& base, const Vec& p) {
  planner::BrushModel m = base;
  for (int i = 0; i < kParams; ++i) {
    const auto& info = kInfo[static_cast<std::size_t>(i)];
    m.*(info.field) = std::clamp(p[i], info.lo, info.hi);
  }
  m.width_max = std::max(m.width_max, m.width_min);
  return m;
}

Vec project(const Vec& p) { return params_of(model_of(planner::BrushModel{}, p)); }

std::vector<planner::Stroke> pick(const CalibrationData& data, const std::vector<std::size_t>& which) {
  std::vector<planner::Stroke> out;
  for (std::size_t i : which) out.push_back(data.strokes.at(i));
  return out;
}

Image render_with(const CalibrationData& data, const planner::BrushModel& model, const std::vector<std::size_t>& which,
                  int threads) {
  const planner::StrokeRenderer renderer(data.raster, model, planner::RenderOptions{threads});
  const auto strokes = pick(data, which);
  return renderer.render(strokes, data.before);
}

/// The Charbonnier residual: e(r)^2 = 2 s^2 (sqrt(1 + (r/s)^2) - 1), which is
/// r^2 for |r| << s and 2 s |r| for |r| >> s; e(r) keeps r's sign and is
/// smooth, so Levenberg-Marquardt on e minimises the smooth L1 loss.
double robust_residual(double r) {
  constexpr double s = kRobustLossScale;
  const double q = r / s;
  return std::copysign(s * std::sqrt(2.0 * q * q / (std::sqrt(1.0 + q * q) + 1.0)), r);
}

/// Residuals (rendered - painted) over the regions of `which`, in a fixed order.
Eigen::VectorXd residuals(const CalibrationData& data, const Image& rendered, const std::vector<std::size_t>& which,
                          FitLoss loss = FitLoss::l2) {
  std::size_t n = 0;
  for (std::size_t i : which) n += 3 * static_cast<std::size_t>(data.cutouts[i].region.count());
  Eigen::VectorXd r(static_cast<Eigen::Index>(n));
  Eigen::Index k = 0;
  for (std::size_t i : which) {
    const PixelRect& g = data.cutouts[i].region;
    for (int v = g.v0; v < g.v1; ++v)
      for (int u = g.u0; u < g.u1; ++u)
        for (int c = 0; c < 3; ++c) r[k++] = rendered.at(u, v, c) - data.after.at(u, v, c);
  }
  if (loss == FitLoss::robust) r = r.unaryExpr(&robust_residual);
  return r;
}

void check_data(const CalibrationData& data) {
  if (data.strokes.size() != data.cutouts.size() || data.strokes.empty())
    throw InputError("calibration data", "", "needs one cut-out per stroke and at least one stroke");
  if (data.before.width != data.raster.width_px || data.before.height != data.raster.height_px ||
      data.after.width != data.raster.width_px || data.after.height != data.raster.height_px)
    throw InputError("calibration data", "", "photos must be raster-sized");
}

/// Where the paint lies against where the model puts it.
void score_placement(StrokeScore& s, const std::vector<double>& planned, const StrokeCutout& cut,
                     const planner::Stroke& stroke, const CanvasRaster& raster) {
  const Eigen::Vector2d middle = planner::centerline_point(stroke, 0.5);
  const Placement p = placement_of(coverage_centroid(cut.alpha, cut.region, raster, middle),
                                   coverage_centroid(planned, cut.region, raster, middle), stroke);
  s.offset = p.offset;
  s.offset_along = p.along;
  s.offset_across = p.across;
}

double mean_of(const std::vector<StrokeScore>& s, double StrokeScore::*f) {
  double sum = 0.0;
  for (const auto& x : s) sum += x.*f;
  return s.empty() ? 0.0 : sum / static_cast<double>(s.size());
}

}  // namespace

std::vector<std::size_t> heldout_indices(std::size_t n, double fraction, std::uint64_t seed) {
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::mt19937_64 rng(seed);
  // Fisher-Yates with our own index draw (std::shuffle's is implementation-defined).
  for (std::size_t i = n; i > 1; --i) std::swap(idx[i - 1], idx[rng() % i]);
  std::size_t k = static_cast<std::size_t>(std::lround(static_cast<double>(n) * fraction));
  if (n >= 2) k = std::clamp<std::size_t>(k, 1, n - 1);
  else k = 0;
  idx.resize(k);
  std::sort(idx.begin(), idx.end());
  return idx;
}

std::vector<StrokeScore> score_strokes(const CalibrationData& data, const planner::BrushModel& model,
                                       const std::vector<std::size_t>& which, int threads) {
  check_data(data);
  const Image rendered = render_with(data, model, which, threads);
  std::vector<StrokeScore> out;
  for (std::size_t i : which) {
    const StrokeCutout& cut = data.cutouts[i];
    StrokeScore s;
    s.stroke = i;
    const auto planned_alpha = paint_alpha(data.before, rendered, cut.region, data.strokes[i].color);
    s.iou = mask_iou(planned_alpha, cut.alpha);
    s.soft_iou = soft_coverage_iou(planned_alpha, cut.alpha);
    const Image a = crop(rendered, cut.region), b = crop(data.after, cut.region);
    s.ssim = planner::ssim(a, b);
    s.l1 = planner::mean_l1(a, b);
    score_placement(s, planned_alpha, cut, data.strokes[i], data.raster);
    out.push_back(s);
  }
  return out;
}

double fit_loss(const CalibrationData& data, const planner::BrushModel& model, const std::vector<std::size_t>& which,
                int threads) {
  check_data(data);
  const Eigen::VectorXd r = residuals(data, render_with(data, model, which, threads), which);
  return r.size() == 0 ? 0.0 : r.squaredNorm() / static_cast<double>(r.size());
}

BrushFitResult fit_brush_model(const CalibrationData& data, const planner::BrushModel& initial, const BrushFitOptions& options) {
  check_data(data);
  validate(initial, "initial brush model");
  BrushFitResult res;
  res.loss = options.loss;
  res.heldout = heldout_indices(data.strokes.size(), options.heldout_fraction, options.seed);
  for (std::size_t i = 0; i < data.strokes.size(); ++i)
    if (!std::binary_search(res.heldout.begin(), res.heldout.end(), i)) res.fit.push_back(i);
  const auto& fit = res.fit;
  // The drag is fitted on the set's bends only; the model keeps it at the
  // largest of them for larger bends (BrushModel::trail_bend_limit).
  planner::BrushModel base = initial;
  base.trail_bend_limit = 0.0;
  for (std::size_t i : fit) base.trail_bend_limit = std::max(base.trail_bend_limit, std::abs(data.strokes[i].bend));

  auto eval = [&](const Vec& p) {
    ++res.renders;
    return residuals(data, render_with(data, model_of(base, p), fit, options.threads), fit, options.loss);
  };
  // Parameters past `active` keep their initial value: their Jacobian
  // columns stay zero, so the step leaves them.
  const int active = fitted_params(options.model_version);
  res.fitted_parameters = active;
  Vec p = project(params_of(base));
  Eigen::VectorXd r = eval(p);
  double loss = r.squaredNorm();
  const double n = std::max<double>(1.0, static_cast<double>(r.size()));
  res.loss_before = loss / n;
  double lambda = 1e-2;
  for (int it = 0; it < options.max_iterations; ++it) {
    res.iterations = it + 1;
    // Central differences in scaled coordinates q = p / scale; a step that
    // would leave the range is taken one-sided.
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(r.size(), kParams);
    for (int i = 0; i < active; ++i) {
      const auto& info = kInfo[static_cast<std::size_t>(i)];
      const double h = 0.25 * info.scale;
      Vec hi = p, lo = p;
      hi[i] = std::min(p[i] + h, info.hi);
      lo[i] = std::max(p[i] - h, info.lo);
      J.col(i) = (eval(hi) - eval(lo)) / ((hi[i] - lo[i]) / info.scale);
    }
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Vec g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::MatrixXd A = JtJ;
      for (int i = 0; i < kParams; ++i) A(i, i) += lambda * (JtJ(i, i) + 1e-9);
      const Vec dq = A.ldlt().solve(-g);
      Vec cand = p;
      for (int i = 0; i < kParams; ++i) cand[i] += dq[i] * kInfo[static_cast<std::size_t>(i)].scale;
      cand = project(cand);
      const Eigen::VectorXd rc = eval(cand);
      const double lc = rc.squaredNorm();
      if (lc < loss) {
        const double gain = (loss - lc) / loss;
        p = cand;
        r = rc;
        loss = lc;
        lambda = std::max(lambda / 3.0, 1e-6);
        improved = true;
        if (gain < 1e-5) it = options.max_iterations;  // converged
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) break;
  }
  res.loss_after = loss / n;
  res.model = model_of(base, p);
  res.heldout_before = score_strokes(data, initial, res.heldout, options.threads);
  res.heldout_after = score_strokes(data, res.model, res.heldout, options.threads);
  res.mean_iou_before = mean_of(res.heldout_before, &StrokeScore::iou);
  res.mean_iou_after = mean_of(res.heldout_after, &StrokeScore::iou);
  res.mean_ssim_before = mean_of(res.heldout_before, &StrokeScore::ssim);
  res.mean_soft_iou_before = mean_of(res.heldout_before, &StrokeScore::soft_iou);
  res.mean_soft_iou_after = mean_of(res.heldout_after, &StrokeScore::soft_iou);
  res.mean_ssim_after = mean_of(res.heldout_after, &StrokeScore::ssim);
  res.mean_offset_before = mean_of(res.heldout_before, &StrokeScore::offset);
  res.mean_offset_after = mean_of(res.heldout_after, &StrokeScore::offset);
  for (const auto& s : res.heldout_after) res.max_offset_after = std::max(res.max_offset_after, s.offset);
  res.model.calibration = planner::BrushCalibration{"", static_cast<int>(res.fit.size()), static_cast<int>(res.heldout.size()),
                                           res.mean_iou_before, res.mean_iou_after};
  return res;
}

}  // namespace sfrida::sim
