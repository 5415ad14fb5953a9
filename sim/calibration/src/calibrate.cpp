#include "sfrida/calibration/calibrate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgproc.hpp>

#include "sfrida/calibration/calibrate_plot.hpp"
#include "sfrida/capture/capture_cv.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/report.hpp"
#include "sfrida/stroke/render.hpp"
#include "sfrida/calibration/calibrate_strokes.hpp"

namespace sfrida::sim {
namespace {

using detail::Axes;
using detail::from_bgr8;
using detail::legend;
using detail::make_axes;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string two_digits(std::size_t i) {
  std::string s = std::to_string(i);
  return s.size() < 2 ? "0" + s : s;
}

/// Fitted width against press depth with the measured points.
Image plot_width(const CalibrationRun& run, const std::vector<StrokeCutout>& rendered_fitted) {
  double ymax = std::max(run.initial.width_at(1.0), run.fit.model.width_at(1.0));
  for (const auto& c : run.data.cutouts) ymax = std::max(ymax, c.painted_width);
  ymax = std::ceil(ymax * 1e3 * 1.15);
  Axes a = make_axes(0.0, 1.0, 0.0, ymax, "stroke width vs press depth (" + run.plan.brush + ")", "press depth z",
                     "width [mm]", 10, 5);
  const cv::Scalar grey(150, 150, 150), blue(200, 90, 30), red(40, 40, 210), green(60, 160, 60);
  for (int i = 0; i < 100; ++i) {
    const double z0 = i / 100.0, z1 = (i + 1) / 100.0;
    cv::line(a.img, a.at(z0, run.initial.width_at(z0) * 1e3), a.at(z1, run.initial.width_at(z1) * 1e3), grey, 2,
             cv::LINE_AA);
    cv::line(a.img, a.at(z0, run.fit.model.width_at(z0) * 1e3), a.at(z1, run.fit.model.width_at(z1) * 1e3), blue, 2,
             cv::LINE_AA);
  }
  const auto& held = run.fit.heldout;
  for (std::size_t i = 0; i < run.data.cutouts.size(); ++i) {
    const double z = run.data.strokes[i].z;
    const cv::Point p = a.at(z, run.data.cutouts[i].painted_width * 1e3);
    if (std::binary_search(held.begin(), held.end(), i)) cv::circle(a.img, p, 4, red, 1, cv::LINE_AA);
    else cv::circle(a.img, p, 3, red, cv::FILLED, cv::LINE_AA);
    const cv::Point q = a.at(z + 0.012, rendered_fitted[i].painted_width * 1e3);
    cv::drawMarker(a.img, q, green, cv::MARKER_CROSS, 7, 1, cv::LINE_AA);
  }
  legend(a, 0, grey, "default model width(z)", false);
  legend(a, 1, blue, "fitted model width(z)", false);
  legend(a, 2, red, "painted (mean width; ring: held out)", true);
  legend(a, 3, green, "fitted model, rendered, same measure", true);
  return from_bgr8(a.img);
}

/// 1 - IoU per held-out stroke, default against fitted model.
Image plot_heldout(const CalibrationRun& run) {
  const auto& before = run.fit.heldout_before;
  const auto& after = run.fit.heldout_after;
  const int n = static_cast<int>(before.size());
  Axes a = make_axes(0.0, std::max(1, n), 0.0, 1.0, "held-out strokes: 1 - IoU, planned vs painted", "held-out stroke",
                     "1 - IoU", std::max(1, n), 5);
  const cv::Scalar grey(150, 150, 150), blue(200, 90, 30);
  for (int i = 0; i < n; ++i) {
    const auto bi = static_cast<std::size_t>(i);
    cv::rectangle(a.img, a.at(i + 0.1, 1.0 - before[bi].iou), a.at(i + 0.48, 0.0), grey, cv::FILLED);
    cv::rectangle(a.img, a.at(i + 0.52, 1.0 - after[bi].iou), a.at(i + 0.9, 0.0), blue, cv::FILLED);
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "default (mean IoU %.3f)", run.fit.mean_iou_before);
  legend(a, 0, grey, buf, true);
  std::snprintf(buf, sizeof buf, "fitted (mean IoU %.3f)", run.fit.mean_iou_after);
  legend(a, 1, blue, buf, true);
  return from_bgr8(a.img);
}

nlohmann::json model_json(const planner::BrushModel& m) {
  nlohmann::json j = to_json(m);
  j.erase("format");
  j.erase("version");
  j.erase("calibration");
  return j;
}

}  // namespace

void validate(const CalibrationOptions& options) {
  using L = CalibrationLimits;
  const std::string file = "calibration options";
  require_integer_in_range(options.width_px, L::width_px, file, "width_px", " px");
  require_integer_in_range(options.batch_size, L::batch_size, file, "batch_size");
  require_integer_in_range(options.fit.max_iterations, L::iterations, file, "fit.max_iterations");
  require_in_range(options.fit.heldout_fraction, L::heldout_fraction, file, "fit.heldout_fraction");
}

CalibrationRun run_calibration(CanvasPainter& painter, const planner::Plan& plan, const planner::BrushModel& initial,
                               const CalibrationOptions& options, const CalibrationProgress& progress) {
  validate(options);
  check_calibration_layout(plan, options.region_margin, options.registration.markers, "calibration plan");
  CalibrationRun run;
  run.plan = plan;
  run.initial = initial;
  run.painter = painter.describe();
  run.region_margin = options.region_margin;
  const CanvasRaster raster = CanvasRaster::with_width(plan.canvas, options.width_px);
  auto shoot = [&](std::size_t k) {
    run.photos.push_back(painter.photograph());
    Registration reg;
    try {
      reg = estimate_registration(run.photos.back(), plan.canvas, options.registration, "photo " + std::to_string(k));
    } catch (const InputError&) {
      // Keep the photo that could not be registered, for a look.
      if (!options.failed_photo.empty()) write_png(options.failed_photo, run.photos.back());
      throw;
    }
    run.registration_rms.push_back(reg.rms_residual);
    run.registered.push_back(warp_to_raster(run.photos.back(), reg, raster));
  };
  const auto t0 = Clock::now();
  shoot(0);
  CalibrationData& data = run.data;
  data.raster = raster;
  data.before = Image(raster.width_px, raster.height_px);
  data.after = Image(raster.width_px, raster.height_px);
  data.strokes = plan.strokes;
  data.cutouts.resize(plan.strokes.size());
  const std::size_t n = plan.strokes.size(), bs = static_cast<std::size_t>(options.batch_size);
  for (std::size_t first = 0, batch = 1; first < n; first += bs, ++batch) {
    const std::size_t last = std::min(n, first + bs);
    painter.paint(std::span<const planner::Stroke>(plan.strokes).subspan(first, last - first));
    shoot(batch);
    const Image& before = run.registered[batch - 1];
    const Image& after = run.registered[batch];
    for (std::size_t i = first; i < last; ++i) {
      StrokeCutout cut = cut_out_stroke(before, after, plan.strokes[i], i, raster, options.region_margin);
      const PixelRect& g = cut.region;
      for (int v = g.v0; v < g.v1; ++v)
        for (int u = g.u0; u < g.u1; ++u)
          for (int c = 0; c < 3; ++c) {
            data.before.at(u, v, c) = before.at(u, v, c);
            data.after.at(u, v, c) = after.at(u, v, c);
          }
      data.cutouts[i] = std::move(cut);
    }
    if (progress) progress("paint", static_cast<int>(last), static_cast<int>(n));
  }
  run.seconds_painting = seconds_since(t0);
  const auto t1 = Clock::now();
  if (progress) progress("fit", 0, 1);
  run.fit = fit_brush_model(data, initial, options.fit);
  if (progress) progress("fit", 1, 1);
  run.seconds_fitting = seconds_since(t1);
  return run;
}

nlohmann::json calibration_report(const CalibrationRun& run) {
  nlohmann::json j = report_header("calibrate", "kind");
  j["painter"] = run.painter;
  j["brush"] = run.plan.brush;
  j["strokes"] = run.plan.strokes.size();
  j["raster"] = {{"width_px", run.data.raster.width_px}, {"height_px", run.data.raster.height_px}};
  j["fit_strokes"] = run.fit.fit;
  j["heldout_strokes"] = run.fit.heldout;
  const auto& f = run.fit;
  j["heldout"] = {{"mean_iou_before", f.mean_iou_before}, {"mean_iou_after", f.mean_iou_after},
                  {"mean_soft_iou_before", f.mean_soft_iou_before}, {"mean_soft_iou_after", f.mean_soft_iou_after},
                  {"mean_ssim_before", f.mean_ssim_before}, {"mean_ssim_after", f.mean_ssim_after},
                  {"mean_offset_m_before", f.mean_offset_before}, {"mean_offset_m_after", f.mean_offset_after},
                  {"max_offset_m_after", f.max_offset_after}};
  auto per = nlohmann::json::array();
  for (std::size_t k = 0; k < f.heldout.size(); ++k) {
    const planner::Stroke& s = run.plan.strokes[f.heldout[k]];
    per.push_back({{"stroke", f.heldout[k]},
                   {"length", s.length},
                   {"bend", s.bend},
                   {"z", s.z},
                   {"iou_before", f.heldout_before[k].iou},
                   {"iou_after", f.heldout_after[k].iou},
                   {"soft_iou_before", f.heldout_before[k].soft_iou},
                   {"soft_iou_after", f.heldout_after[k].soft_iou},
                   {"ssim_before", f.heldout_before[k].ssim},
                   {"ssim_after", f.heldout_after[k].ssim},
                   {"l1_before", f.heldout_before[k].l1},
                   {"l1_after", f.heldout_after[k].l1},
                   {"offset_m_before", f.heldout_before[k].offset},
                   {"offset_m_after", f.heldout_after[k].offset},
                   {"offset_along_m_after", f.heldout_after[k].offset_along},
                   {"offset_across_m_after", f.heldout_after[k].offset_across}});
  }
  j["heldout_per_stroke"] = per;
  auto cuts = nlohmann::json::array();
  for (const auto& c : run.data.cutouts)
    cuts.push_back({{"stroke", c.stroke},
                    {"painted_length", c.painted_length},
                    {"painted_width", c.painted_width},
                    {"area", c.area},
                    {"opacity", c.opacity},
                    {"color", {c.color.r, c.color.g, c.color.b}}});
  j["cutouts"] = cuts;
  j["fit"] = {{"loss_before", f.loss_before}, {"loss_after", f.loss_after}, {"iterations", f.iterations},
              {"renders", f.renders},
              {"loss", f.loss == FitLoss::robust ? "robust" : "l2"},
              {"model_version", f.fitted_parameters == 13 ? 2 : 3},
              {"method", "Levenberg-Marquardt, central-difference Jacobian over " +
                             std::to_string(f.fitted_parameters) + " parameters"}};
  j["model_before"] = model_json(run.initial);
  j["model_after"] = model_json(f.model);
  j["registration_rms_m"] = run.registration_rms;
  if (run.drag_trail)
    j["drag_trail"] = {{"used_scale", run.drag_trail->used_scale}, {"fitted_scale", run.drag_trail->fitted_scale},
                       {"mean_along_m", run.drag_trail->mean_along}, {"mean_across_m", run.drag_trail->mean_across},
                       {"strokes", run.drag_trail->strokes}};
  return j;
}

void write_calibration_outputs(const std::filesystem::path& dir, const CalibrationRun& run,
                               const nlohmann::json& report_extra) {
  ensure_output_dir(dir);
  ensure_output_dir(dir / "photos");
  for (std::size_t i = 0; i < run.photos.size(); ++i) {
    write_png(dir / "photos" / ("photo_" + two_digits(i) + ".png"), run.photos[i]);
    write_png(dir / "photos" / ("registered_" + two_digits(i) + ".png"), run.registered[i]);
  }
  planner::write_plan(dir / "plan.json", run.plan);
  const Image blank(run.data.raster.width_px, run.data.raster.height_px);
  const planner::StrokeRenderer before(run.data.raster, run.initial, planner::RenderOptions{1});
  const planner::StrokeRenderer after(run.data.raster, run.fit.model, planner::RenderOptions{1});
  write_png(dir / "planned_default.png", before.render(run.plan.strokes, blank));
  const Image fitted_render = after.render(run.plan.strokes, run.data.before);
  write_png(dir / "planned_fitted.png", after.render(run.plan.strokes, blank));
  std::vector<StrokeCutout> rendered_cuts;
  for (std::size_t i = 0; i < run.plan.strokes.size(); ++i)
    rendered_cuts.push_back(
        cut_out_stroke(run.data.before, fitted_render, run.plan.strokes[i], i, run.data.raster,
                       run.region_margin));
  write_png(dir / "width_vs_depth.png", plot_width(run, rendered_cuts));
  write_png(dir / "heldout_error.png", plot_heldout(run));
  nlohmann::json report = calibration_report(run);
  report.update(report_extra);
  write_json_atomic(dir / "report.json", report);
  // Wall times differ run to run: apart from report.json (docs/reliability.md#determinism).
  write_json_atomic(dir / "timings.json", {{"format", "sfrida.timings"},
                                           {"version", 1},
                                           {"command", "calibrate"},
                                           {"painting_s", run.seconds_painting},
                                           {"fitting_s", run.seconds_fitting}});
  if (run.brush && run.drag_trail) {
    BrushSpec fitted = *run.brush;
    fitted.drag_trail_scale = run.drag_trail->fitted_scale;
    write_brush_spec(dir / "brush.json", fitted);
  }
  planner::BrushModel model = run.fit.model;
  if (model.calibration) model.calibration->run = dir.string();
  // The model last: its presence means the run finished.
  planner::write_brush_model(dir / "brush_model.json", model);
}

}  // namespace sfrida::sim
