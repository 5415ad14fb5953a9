#include "common/canvas_metrics.hpp"

#include "sfrida/core/color_difference.hpp"
#include "sfrida/objective/image_losses.hpp"

namespace sfrida::app {

nlohmann::json canvas_metrics(const Image& reference, const Image& canvas_at_raster) {
  double de = 0.0;
  for (int v = 0; v < reference.height; ++v)
    for (int u = 0; u < reference.width; ++u) de += ciede2000(reference.pixel(u, v), canvas_at_raster.pixel(u, v));
  de /= static_cast<double>(reference.width) * reference.height;
  return {{"ssim", planner::ssim(reference, canvas_at_raster)},
          {"l1", planner::mean_l1(reference, canvas_at_raster)},
          {"mean_delta_e2000", de}};
}

}  // namespace sfrida::app
