#pragma once
/// What is drawn over a video frame after rendering (docs/twin.md#video): a
/// picture-in-picture inset and a caption. OpenCV's drawing, so frames stay
/// byte-identical run to run.
#include <string>
#include <vector>

#include "sfrida/render/offscreen_renderer.hpp"

namespace sfrida::sim {

/// Where an inset goes in a frame [px], its top-left corner and size.
struct FrameBox {
  int x{}, y{}, width{}, height{};
};

/// The inset's place in a frame of `frame_width` x `frame_height`: the
/// top-right corner, `width` wide, `aspect` = width / height, a margin of 2 %
/// of the frame's height.
FrameBox top_right_inset(int frame_width, int frame_height, int width, double aspect);

/// Copies `inset` into `frame` at `box` (its size must be the box's) with a
/// 2-pixel white frame around it. Throws std::invalid_argument when it does not
/// fit.
void draw_inset(RgbFrame& frame, const RgbFrame& inset, const FrameBox& box);

/// Writes `lines` in the top-left corner, white on a dark translucent band,
/// scaled with the frame's height.
void draw_caption(RgbFrame& frame, const std::vector<std::string>& lines);

}  // namespace sfrida::sim
