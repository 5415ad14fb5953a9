#pragma once
/// ArUco markers at the canvas corners, part of the canvas texture, so a
/// photograph of the canvas can be registered to canvas frame C
/// (docs/calibration.md#markers-and-registration). No MuJoCo here: the twin's
/// paint buffer and the synthetic tests draw the same markers through these
/// functions.
#include <array>
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sfrida/core/canvas.hpp"
#include "sfrida/core/image.hpp"

namespace sfrida::sim {

/// Where the markers go and which ones they are.
struct MarkerLayout {
  int dictionary{0};                 ///< cv::aruco::PREDEFINED_DICTIONARY_NAME, 0 = DICT_4X4_50
  std::array<int, 4> ids{0, 1, 2, 3};  ///< top-left, top-right, bottom-right, bottom-left (seen from above)
  double size{0.016};                ///< side of a marker, black border included [m]
  double margin{0.004};              ///< white gap between the canvas edge and a marker [m]
  bool operator==(const MarkerLayout&) const = default;
};

/// One marker's identity and its four outer corners in frame C [m], in
/// ArUco's order (the marker's own top-left, top-right, bottom-right,
/// bottom-left when drawn upright, i.e. with canvas +y up).
struct MarkerGeometry {
  int id{};
  std::array<Eigen::Vector2d, 4> corners_C{};
};

/// The four corner markers of `canvas` under `layout`.
std::vector<MarkerGeometry> canvas_marker_geometry(const CanvasSize& canvas, const MarkerLayout& layout = {});

/// True when p_C lies within `clearance` [m] of a marker square (or inside it):
/// strokes of a calibration set keep out of these zones.
bool near_marker(const CanvasSize& canvas, const MarkerLayout& layout, const Eigen::Vector2d& p_C,
                 double clearance);

/// Calls `blend(u, v, inside, black)` for every pixel of `raster` that a
/// marker touches, with the fractions of the pixel (4x4 samples) inside the
/// marker square and on its black modules.
void for_each_marker_pixel(const CanvasRaster& raster, const MarkerLayout& layout,
                           const std::function<void(int, int, double, double)>& blend);

/// Draws the markers into a canvas texture laid over `raster` (same size as
/// the image). Pixels are 4x4 supersampled, so edges are exact to a fraction
/// of a pixel at any pixels-per-metre. Black is 0, the marker's white is 1.
void draw_canvas_markers(Image& image, const CanvasRaster& raster, const MarkerLayout& layout = {});

/// The same for an 8-bit OpenCV image (1, 3 or 4 channels; channel order
/// does not matter, alpha is left alone), e.g. the twin's texture buffer.
/// Throws InputError when the image size differs from the raster.
void draw_canvas_markers(cv::Mat& image, const CanvasRaster& raster, const MarkerLayout& layout = {});

}  // namespace sfrida::sim
