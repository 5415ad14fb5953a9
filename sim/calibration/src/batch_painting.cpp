#include "sfrida/calibration/batch_painting.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sfrida/core/error.hpp"

namespace sfrida::sim {

std::vector<std::size_t> batch_starts(std::size_t strokes, int batches) {
  if (batches < 1) throw std::invalid_argument("batch_starts: batches must be at least 1");
  const auto B = std::min<std::size_t>(static_cast<std::size_t>(batches), std::max<std::size_t>(strokes, 1));
  std::vector<std::size_t> starts;
  for (std::size_t k = 0; k <= B; ++k) starts.push_back(strokes * k / B);
  return starts;
}

namespace {

// A resumed state must be one of this plan's: the caller read it from a
// checkpoint that was checked against the run (docs/reliability.md#resume).
void check_resume_state(const BatchPaintingState& s, const planner::Plan& plan, int batches) {
  if (s.executed.strokes.size() != plan.strokes.size() || s.batch < 0 || s.batch >= batches ||
      s.markers_found.size() != static_cast<std::size_t>(s.batch))
    throw std::invalid_argument("paint_in_batches: the state to resume from is not one of this plan's batches");
}

}  // namespace

BatchPaintingResult paint_in_batches(CanvasPainter& painter, const planner::Plan& plan, const planner::Objective& objective,
                                     const planner::BrushModel& model, const planner::PlanOptions& plan_options,
                                     const BatchPaintingOptions& options, const BatchPaintingHooks& hooks,
                                     const BatchPaintingState* resume) {
  const std::string who = "batch painting options";
  require_integer_in_range(options.batches, BatchPaintingLimits::batches, who, "batches");
  require_integer_in_range(options.replan_iterations, BatchPaintingLimits::replan_iterations, who, "replan_iterations");
  const std::size_t n = plan.strokes.size();
  BatchPaintingResult res;
  res.batch_starts = batch_starts(n, options.batches);
  const int B = static_cast<int>(res.batch_starts.size()) - 1;
  planner::PlanOptions popt = plan_options;
  popt.canvas = plan.canvas;
  popt.brush = plan.brush;
  popt.strokes = static_cast<int>(n);
  if (popt.fixed_palette.empty()) popt.fixed_palette = plan.palette;
  const CanvasRaster raster = CanvasRaster::with_width(plan.canvas, popt.width_px);
  BatchPaintingState state;
  if (resume != nullptr) {
    check_resume_state(*resume, plan, B);
    state = *resume;
  } else {
    state.executed = plan;
    // The blank canvas shows every marker; later photos may have some
    // painted over, and then reuse the last good registration (the camera
    // does not move).
    state.registration =
        estimate_registration(painter.photograph(), plan.canvas, options.registration, "photo of the blank canvas");
  }
  for (; state.batch < B; ++state.batch) {
    const int k = state.batch;
    if (hooks.batch_starting) hooks.batch_starting(state);
    const std::size_t first = res.batch_starts[static_cast<std::size_t>(k)];
    const std::size_t end = res.batch_starts[static_cast<std::size_t>(k) + 1];
    painter.paint(std::span<const planner::Stroke>(state.executed.strokes).subspan(first, end - first));
    if (hooks.batch_done) hooks.batch_done(k + 1, B);
    if (k + 1 == B && !options.photograph_last) break;  // nothing left to re-plan
    const Image photo = painter.photograph();
    if (hooks.photographed) hooks.photographed(k + 1, photo);
    const std::string what = "photo after batch " + std::to_string(k + 1);
    try {
      state.registration = estimate_registration(photo, plan.canvas, options.registration, what);
      state.markers_found.push_back(static_cast<int>(state.registration.marker_ids.size()));
    } catch (const InputError&) {
      state.markers_found.push_back(0);
    }
    Image photographed = warp_to_raster(photo, state.registration, raster);
    if (options.white_balance) white_balance(photographed);
    if (hooks.registered) hooks.registered(k + 1, photographed);
    if (k + 1 == B) break;  // the last photo (photograph_last): no re-plan follows
    const planner::PlanResult re =
        planner::replan_remaining(objective, state.executed, end, options.replan_iterations, popt, model, photographed,
                                  hooks.replan_progress);
    // Painted strokes are what they are; only the rest changes.
    for (std::size_t i = end; i < n; ++i) state.executed.strokes[i] = re.plan.strokes.at(i);
  }
  res.executed = std::move(state.executed);
  res.markers_found = std::move(state.markers_found);
  return res;
}

}  // namespace sfrida::sim
