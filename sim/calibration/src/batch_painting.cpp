#include "sfrida/calibration/batch_painting.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "sfrida/core/error.hpp"

namespace sfrida::sim {

BatchPaintingResult paint_in_batches(CanvasPainter& painter, const planner::Plan& plan, const planner::Objective& objective,
                                     const planner::BrushModel& model, const planner::PlanOptions& plan_options,
                                     const BatchPaintingOptions& options, const BatchProgress& progress) {
  if (options.batches < 1) throw InputError("--batches", "", "must be at least 1");
  if (options.replan_iterations < 0) throw InputError("--replan-iterations", "", "must be at least 0");
  const std::size_t n = plan.strokes.size();
  const int B = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(options.batches), std::max<std::size_t>(n, 1)));
  BatchPaintingResult res;
  res.executed = plan;
  for (int k = 0; k <= B; ++k) res.batch_starts.push_back(n * static_cast<std::size_t>(k) / static_cast<std::size_t>(B));
  planner::PlanOptions popt = plan_options;
  popt.canvas = plan.canvas;
  popt.brush = plan.brush;
  popt.strokes = static_cast<int>(n);
  if (popt.fixed_palette.empty()) popt.fixed_palette = plan.palette;
  const CanvasRaster raster = CanvasRaster::with_width(plan.canvas, popt.width_px);
  // The blank canvas shows every marker; later photos may have some painted
  // over, and then reuse this registration (the camera does not move).
  std::optional<Registration> last =
      estimate_registration(painter.photograph(), plan.canvas, options.registration, "photo of the blank canvas");
  for (int k = 0; k < B; ++k) {
    const std::size_t first = res.batch_starts[static_cast<std::size_t>(k)];
    const std::size_t end = res.batch_starts[static_cast<std::size_t>(k) + 1];
    painter.paint(std::span<const planner::Stroke>(res.executed.strokes).subspan(first, end - first));
    if (progress) progress(k + 1, B);
    if (k + 1 == B && !options.photograph_last) break;  // nothing left to re-plan
    res.photos.push_back(painter.photograph());
    const std::string what = "photo after batch " + std::to_string(k + 1);
    try {
      last = estimate_registration(res.photos.back(), plan.canvas, options.registration, what);
      res.markers_found.push_back(static_cast<int>(last->marker_ids.size()));
    } catch (const InputError&) {
      res.markers_found.push_back(0);
    }
    Image photographed = warp_to_raster(res.photos.back(), *last, raster);
    if (options.white_balance) white_balance(photographed);
    res.registered.push_back(photographed);
    if (k + 1 == B) break;
    const planner::PlanResult re =
        planner::replan_remaining(objective, res.executed, end, options.replan_iterations, popt, model, photographed);
    // Painted strokes are what they are; only the rest changes.
    for (std::size_t i = end; i < n; ++i) res.executed.strokes[i] = re.plan.strokes.at(i);
  }
  return res;
}

}  // namespace sfrida::sim
