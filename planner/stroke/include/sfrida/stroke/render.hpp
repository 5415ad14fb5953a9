#pragma once
/// The differentiable stroke renderer (docs/stroke_model.md#forward-model).
/// Forward: strokes composited in plan order over a background,
/// C <- C (1 - a) + a color. Backward: d(loss)/d(every stroke parameter) from
/// d(loss)/d(image), through overlapping strokes.
#include <memory>
#include <span>
#include <vector>

#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/core/canvas.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/stroke/stroke.hpp"

namespace sfrida::planner {

/// Gradient of a loss with respect to one stroke's parameters.
struct StrokeGradient {
  double x{}, y{}, angle{}, length{}, bend{}, z{};
  Rgb color{};
  bool operator==(const StrokeGradient&) const = default;
};

struct RenderOptions {
  int threads{0};  ///< 0: all hardware threads; the output does not depend on it
  /// The AVX2 forms of the per-pixel loops where the CPU has AVX2; off, the
  /// scalar forms. The output does not depend on it either (same operations,
  /// same order; render_test checks).
  bool simd{true};
};

/// Keeps what the forward pass needs for the backward pass (warm state);
/// one renderer per optimization.
class StrokeRenderer {
 public:
  StrokeRenderer(const CanvasRaster& raster, const BrushModel& model, RenderOptions options = {});

  /// Renders `strokes` over `background` (same raster size) and remembers the
  /// pass for backward().
  const Image& forward(std::span<const Stroke> strokes, const Image& background);

  /// Gradients for the strokes of the last forward(); `dloss_dimage` has the
  /// layout of Image::rgb. Returns one StrokeGradient per stroke.
  std::vector<StrokeGradient> backward(std::span<const double> dloss_dimage);

  /// Renders without keeping state (e.g. `sfrida render`).
  Image render(std::span<const Stroke> strokes, const Image& background) const;

  const CanvasRaster& raster() const { return raster_; }
  const BrushModel& model() const { return model_; }

 private:
  CanvasRaster raster_;
  BrushModel model_;
  RenderOptions options_;
  // The forward pass's record (footprints, alphas, pre-stroke colors) lives
  // in the implementation.
  struct Tape;
  std::shared_ptr<Tape> tape_;
};

}  // namespace sfrida::planner
