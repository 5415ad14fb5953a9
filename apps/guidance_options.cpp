// Placeholder until the guidance issue lands: no guidance options yet.
#include "guidance_options.hpp"

namespace sfrida::app {

struct GuidanceCli {};

std::shared_ptr<GuidanceCli> add_guidance_options(CLI::App*) { return std::make_shared<GuidanceCli>(); }

bool has_guidance(const GuidanceCli&) { return false; }

void add_guidance_terms(const GuidanceCli&, const CanvasRaster&, Objective&) {}

Image initial_canvas(const GuidanceCli&, const CanvasRaster& raster) {
  return Image(raster.width_px, raster.height_px, Rgb{1.0, 1.0, 1.0});
}

}  // namespace sfrida::app
