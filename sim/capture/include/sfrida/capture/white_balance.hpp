#pragma once
/// White balance of a registered canvas photo: the paper reads white, as the
/// planner's raster assumes (a camera's exposure and light tint it).
#include "sfrida/core/image.hpp"

namespace sfrida::sim {

/// Scales each channel so its 98th percentile is 1 (the canvas white; the
/// paper covers most of a canvas photo), then clamps. A channel whose 98th
/// percentile is below 0.2 (not a canvas photo worth correcting) is left alone.
void white_balance(Image& image);

}  // namespace sfrida::sim
