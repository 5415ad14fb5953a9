#pragma once
/// FRIDA's execution loop: paint the plan in B batches; after each batch
/// photograph and register the canvas and re-plan the remaining strokes on
/// the photographed canvas (150 iterations a re-plan by default). The loop
/// can be interrupted and continued: its state at the start of each batch
/// is handed out (a checkpoint) and taken back (docs/reliability.md#batched-runs).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "sfrida/core/image.hpp"
#include "sfrida/core/range.hpp"
#include "sfrida/objective/objective.hpp"
#include "sfrida/optimize/optimize.hpp"
#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/stroke/plan.hpp"
#include "sfrida/calibration/calibrate_painter.hpp"
#include "sfrida/capture/registration.hpp"
#include "sfrida/capture/white_balance.hpp"  // white_balance(), applied to each registered photo

namespace sfrida::sim {

/// The ranges of the batch options: paint_in_batches checks them, and
/// `sfrida paint` checks and documents --batches and --replan-iters with them.
struct BatchPaintingLimits {
  static constexpr Range batches{1, 100};
  static constexpr Range replan_iterations{0, 10000};
};

struct BatchPaintingOptions {
  int batches{3};               ///< B, BatchPaintingLimits::batches; 1 executes the plan as it is
  int replan_iterations{150};   ///< per re-plan (FRIDA: 150 after a 1500-iteration plan; sfrida paint: its --iters), BatchPaintingLimits::replan_iterations
  RegistrationOptions registration{};
  bool white_balance{true};     ///< scale the registered photo so the canvas white reads 1
  /// Photograph and register the canvas after the last batch too (no
  /// re-plan follows): a painter without a canvas of its own (photos of a
  /// real one) gives the finished canvas this way.
  bool photograph_last{false};
};

/// Where the loop stands at the start of a batch: all it needs to go on.
struct BatchPaintingState {
  planner::Plan executed;          ///< strokes before the batch as painted, the rest as last re-planned
  int batch{0};                    ///< the batch about to be painted (0-based)
  std::vector<int> markers_found;  ///< per photo so far (one per batch painted before); 0: the registration was reused
  Registration registration;       ///< the last good registration (of the blank canvas at first)
};

struct BatchPaintingResult {
  planner::Plan executed;                 ///< the strokes as finally painted
  std::vector<std::size_t> batch_starts;  ///< first stroke of each batch, then the end
  std::vector<int> markers_found;         ///< per photo; 0 when the last good registration was reused
};

/// What the caller hears of the loop.
struct BatchPaintingHooks {
  /// Before each batch is painted, with the state to continue from (write a
  /// checkpoint here; the painter may be interrupted during the batch).
  std::function<void(const BatchPaintingState&)> batch_starting;
  /// After each batch but the last (and the last with photograph_last):
  /// batch k (1-based) painted and photographed, the photo as taken.
  std::function<void(int, const Image&)> photographed;
  /// The same photo registered onto the planner's raster (and
  /// white-balanced), before the re-plan.
  std::function<void(int, const Image&)> registered;
  /// After each batch: (batches done, batches).
  std::function<void(int, int)> batch_done;
  /// The re-plans' progress, each iteration (planner::PlanProgress): where a
  /// caller can stop the loop between a batch and the next.
  planner::PlanProgress replan_progress;
};

/// Runs the loop on `painter`. From the start (`resume` null: the canvas is
/// blank; its photo, taken first, gives the registration that a later photo
/// with covered markers reuses, the camera not moving), or from `*resume`, a
/// state batch_starting handed out, with the painter's canvas as it was then.
/// `plan_options` gives the raster (width_px), seed and threads the re-plans
/// use. Throws InputError for options outside BatchPaintingLimits, and
/// std::invalid_argument for a `resume` state that is not one of this plan.
BatchPaintingResult paint_in_batches(CanvasPainter& painter, const planner::Plan& plan, const planner::Objective& objective,
                                     const planner::BrushModel& model, const planner::PlanOptions& plan_options,
                                     const BatchPaintingOptions& options, const BatchPaintingHooks& hooks = {},
                                     const BatchPaintingState* resume = nullptr);

/// First stroke of each of the `batches` batches of `strokes` strokes, then `strokes`.
std::vector<std::size_t> batch_starts(std::size_t strokes, int batches);

}  // namespace sfrida::sim
