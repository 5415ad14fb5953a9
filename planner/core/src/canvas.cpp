#include "sfrida/core/canvas.hpp"

#include <cmath>

namespace sfrida {

CanvasRaster CanvasRaster::with_width(const CanvasSize& canvas, int width_px) {
  const int height_px = std::max(1, static_cast<int>(std::lround(width_px * canvas.height / canvas.width)));
  return CanvasRaster{canvas, width_px, height_px};
}

}  // namespace sfrida
