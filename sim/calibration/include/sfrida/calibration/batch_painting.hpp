#pragma once
/// FRIDA's execution loop: paint the plan in B batches; after each batch
/// photograph and register the canvas and re-plan the remaining strokes on
/// the photographed canvas (150 iterations a re-plan by default).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/objective/objective.hpp"
#include "sfrida/optimize/optimize.hpp"
#include "sfrida/stroke/plan.hpp"
#include "sfrida/calibration/calibrate_painter.hpp"
#include "sfrida/capture/registration.hpp"
#include "sfrida/capture/white_balance.hpp"  // white_balance(), applied to each registered photo

namespace sfrida::sim {

struct BatchPaintingOptions {
  int batches{3};               ///< B >= 1; 1 executes the plan as it is
  int replan_iterations{150};   ///< FRIDA's default per re-plan
  RegistrationOptions registration{};
  bool white_balance{true};     ///< scale the registered photo so the canvas white reads 1
  /// Photograph and register the canvas after the last batch too (no
  /// re-plan follows): a painter without a canvas of its own (photos of a
  /// real one) gives the finished canvas this way.
  bool photograph_last{false};
};

struct BatchPaintingResult {
  planner::Plan executed;                          ///< the strokes as finally painted
  std::vector<std::size_t> batch_starts;  ///< first stroke of each batch, then the end
  std::vector<Image> photos;              ///< after each batch but the last (and the last with photograph_last)
  std::vector<Image> registered;          ///< the same on the planner's raster (white-balanced)
  std::vector<int> markers_found;         ///< per photo; 0 when the last good registration was reused
};

/// Called after each batch: (batches done, batches).
using BatchProgress = std::function<void(int, int)>;

/// Runs the loop on `painter` (blank canvas). `plan_options` gives the raster
/// (width_px), seed and threads the re-plans use. A photo whose markers are
/// covered by paint reuses the previous registration (the camera does not
/// move) of the blank canvas, photographed first.
BatchPaintingResult paint_in_batches(CanvasPainter& painter, const planner::Plan& plan, const planner::Objective& objective,
                                     const planner::BrushModel& model, const planner::PlanOptions& plan_options,
                                     const BatchPaintingOptions& options, const BatchProgress& progress = {});

}  // namespace sfrida::sim
