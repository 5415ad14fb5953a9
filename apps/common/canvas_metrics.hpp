#pragma once
// How close a painted canvas is to a reference (the plan's rendering or the
// target): the figures `sfrida paint` reports and `sfrida render --compare`
// prints.
#include <nlohmann/json.hpp>

#include "sfrida/core/image.hpp"

namespace sfrida::app {

// SSIM, mean L1 and mean CIEDE2000 of `canvas_at_raster` against
// `reference`; both must have the same size.
nlohmann::json canvas_metrics(const Image& reference, const Image& canvas_at_raster);

}  // namespace sfrida::app
