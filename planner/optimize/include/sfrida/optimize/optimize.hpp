#pragma once
/// The stroke optimizer: FRIDA's planner (RMSprop on the strokes through the
/// differentiable renderer; shuffled grid start, reshuffles, sort by color,
/// k-means palette and CIEDE2000 snapping from half-way).
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/core/canvas.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/core/range.hpp"
#include "sfrida/objective/objective.hpp"
#include "sfrida/stroke/palette.hpp"
#include "sfrida/stroke/stroke.hpp"
#include "sfrida/stroke/plan.hpp"

namespace sfrida::planner {

/// RMSprop learning rates per parameter group (FRIDA's), before lr_scale and
/// the schedule. They apply to normalised parameters: x / canvas width,
/// y / canvas height, angle [rad], length / StrokeLimits::max_length,
/// bend / StrokeLimits::max_bend, z, and the sRGB channels.
struct LearningRates {
  double position{5e-3};
  double rotation{1e-2};
  double color{5e-3};
  double bend{3e-3};
  double length{3e-3};
  double z{1e-2};
  bool operator==(const LearningRates&) const = default;
};

/// The ranges of the planner's options: validate() checks PlanOptions
/// against them, and the CLI checks and documents its options with them.
struct PlanLimits {
  static constexpr Range strokes{1, 5000};
  static constexpr Range iterations{0, 10000};
  static constexpr Range palette_size{1, kMaxPaletteColors};
  static constexpr Range fixed_palette_size{0, kMaxPaletteColors};
  static constexpr Range width_px{16, 2048};
  static constexpr Range lr_scale{0.0, 100.0, true};
  static constexpr Range learning_rate{0.0, 1.0};
  static constexpr Range canvas_side{0.01, 2.0};  ///< canvas width and height [m]
  static constexpr Range threads{0, 256};
  static constexpr Range max_bend{0.0, StrokeLimits::max_bend};  ///< [m]
};

struct PlanOptions {
  int strokes{400};             ///< number of strokes, PlanLimits::strokes
  int iterations{400};          ///< optimization iterations, PlanLimits::iterations
  int palette_size{12};         ///< K of the k-means palette, PlanLimits::palette_size (ignored with fixed_palette)
  std::vector<Rgb> fixed_palette{};  ///< when non-empty, colors snap to these
  std::uint64_t seed{0};
  int width_px{256};            ///< planner raster width, PlanLimits::width_px
  double lr_scale{0.2};         ///< FRIDA multiplies every learning rate by 0.2
  LearningRates learning_rates{};
  CanvasSize canvas{};
  std::string brush{"round_8mm"};
  int threads{0};               ///< renderer threads, 0 = all
  /// Largest |bend| a planned stroke may take [m], on top of StrokeLimits'
  /// min(length, 0.03): a calibrated stroke model predicts only the bends it
  /// was fitted on (docs/planner.md#the-strokes-the-model-knows).
  double max_bend{StrokeLimits::max_bend};
  /// When not empty (raster size), each stroke's initial color is this
  /// image's color under its start point (e.g. the target image); otherwise
  /// a deterministic draw around mid-grey.
  Image color_source{};
};

/// Throws InputError (file "plan options") when an option is outside its PlanLimits range.
void validate(const PlanOptions& options);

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

/// Optimizes strokes so the painting over `background` minimises `objective`.
/// Deterministic for a given seed whatever the thread count.
PlanResult optimize_plan(const Objective& objective, const PlanOptions& options, const BrushModel& model,
                         const Image& background, const PlanProgress& progress = {});

/// Re-optimizes the strokes from `first` on, over a background that already
/// shows the earlier strokes (FRIDA's re-plan after a photographed batch).
PlanResult replan_remaining(const Objective& objective, const Plan& plan, std::size_t first, int iterations,
                            const PlanOptions& options, const BrushModel& model, const Image& photographed,
                            const PlanProgress& progress = {});

}  // namespace sfrida::planner
