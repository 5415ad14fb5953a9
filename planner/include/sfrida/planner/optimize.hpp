#pragma once
/// The stroke optimiser: FRIDA's planner (RMSprop on the strokes through the
/// differentiable renderer; shuffled grid start, reshuffles, sort by colour,
/// k-means palette and CIEDE2000 snapping from half-way).
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "sfrida/planner/brush_model.hpp"
#include "sfrida/planner/canvas.hpp"
#include "sfrida/planner/image.hpp"
#include "sfrida/planner/objective.hpp"
#include "sfrida/planner/plan.hpp"

namespace sfrida {

struct PlanOptions {
  int strokes{400};             ///< number of strokes
  int iterations{400};          ///< optimisation iterations
  int palette_size{12};         ///< K of the k-means palette (ignored with fixed_palette)
  std::vector<Rgb> fixed_palette{};  ///< when non-empty, colours snap to these
  std::uint64_t seed{0};
  int width_px{256};            ///< planner raster width
  double lr_scale{0.2};         ///< FRIDA multiplies every learning rate by 0.2
  CanvasSize canvas{};
  std::string brush{"round_8mm"};
  int threads{0};               ///< renderer threads, 0 = all
};

/// One point of the loss curve.
struct LossSample {
  int iteration{};
  double total{};
  std::vector<double> terms{};  ///< unweighted, in Objective::entries() order
};

struct PlanResult {
  Plan plan;
  Image planned;                    ///< the plan rendered over the background
  Image initial;                    ///< the initial grid rendered
  std::vector<LossSample> curve;    ///< first, every few iterations, last
};

/// Called after each iteration with (done, total, current loss).
using PlanProgress = std::function<void(int, int, double)>;

/// Optimises strokes so the painting over `background` minimises `objective`.
/// Deterministic for a given seed whatever the thread count.
PlanResult optimize_plan(const Objective& objective, const PlanOptions& options, const BrushModel& model,
                         const Image& background, const PlanProgress& progress = {});

/// Re-optimises the strokes from `first` on, over a background that already
/// shows the earlier strokes (FRIDA's re-plan after a photographed batch).
PlanResult replan_remaining(const Objective& objective, const Plan& plan, std::size_t first, int iterations,
                            const PlanOptions& options, const BrushModel& model, const Image& photographed,
                            const PlanProgress& progress = {});

}  // namespace sfrida
