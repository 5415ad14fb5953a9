#include "sfrida/capture/markers.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include <opencv2/aruco.hpp>

#include "sfrida/core/error.hpp"

namespace sfrida::sim {
namespace {

constexpr int kSuper = 4;  // samples per pixel side

/// The marker's modules (border included) as a (bits+2)^2 grid, 0 black.
cv::Mat marker_modules(const MarkerLayout& layout, int id) {
  const auto dict = cv::aruco::getPredefinedDictionary(layout.dictionary);
  const int modules = dict->markerSize + 2;
  cv::Mat bits;
  cv::aruco::drawMarker(dict, id, modules, bits, 1);
  return bits;
}

}  // namespace

void for_each_marker_pixel(const CanvasRaster& raster, const MarkerLayout& layout,
                           const std::function<void(int, int, double, double)>& blend) {
  for (const auto& g : canvas_marker_geometry(raster.canvas, layout)) {
    const cv::Mat bits = marker_modules(layout, g.id);
    const int modules = bits.rows;
    // corners_C[3] is the bottom-left (x0, y0); the square spans size in x and y.
    const Eigen::Vector2d lo = g.corners_C[3];
    const Eigen::Vector2d top_left_px = raster.to_pixel(g.corners_C[0]);
    const Eigen::Vector2d bottom_right_px = raster.to_pixel(g.corners_C[2]);
    const int u0 = std::max(0, static_cast<int>(std::floor(top_left_px.x())) - 1);
    const int v0 = std::max(0, static_cast<int>(std::floor(top_left_px.y())) - 1);
    const int u1 = std::min(raster.width_px - 1, static_cast<int>(std::ceil(bottom_right_px.x())) + 1);
    const int v1 = std::min(raster.height_px - 1, static_cast<int>(std::ceil(bottom_right_px.y())) + 1);
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        int inside = 0, black = 0;
        for (int sv = 0; sv < kSuper; ++sv)
          for (int su = 0; su < kSuper; ++su) {
            const Eigen::Vector2d p_C = raster.to_canvas({u + (su + 0.5) / kSuper, v + (sv + 0.5) / kSuper});
            const double mx = (p_C.x() - lo.x()) / layout.size * modules;
            const double my = (lo.y() + layout.size - p_C.y()) / layout.size * modules;  // row 0 at the top
            if (mx < 0.0 || my < 0.0 || mx >= modules || my >= modules) continue;
            ++inside;
            if (bits.at<unsigned char>(static_cast<int>(my), static_cast<int>(mx)) < 128) ++black;
          }
        if (inside > 0) blend(u, v, inside / double(kSuper * kSuper), black / double(kSuper * kSuper));
      }
  }
}

namespace {

void check_layout(const CanvasSize& canvas, const MarkerLayout& layout) {
  if (!(layout.size > 0.0) || layout.margin < 0.0 || 2.0 * (layout.size + layout.margin) > std::min(canvas.width, canvas.height))
    throw InputError("marker layout", "size", "markers of " + format_number(layout.size) + " m with margin " +
                                                  format_number(layout.margin) + " m do not fit the canvas");
}

}  // namespace

std::vector<MarkerGeometry> canvas_marker_geometry(const CanvasSize& canvas, const MarkerLayout& layout) {
  check_layout(canvas, layout);
  const double s = layout.size, m = layout.margin;
  // Lower-left corners (x0, y0) of the squares: top-left, top-right, bottom-right, bottom-left.
  const std::array<Eigen::Vector2d, 4> lower_left{Eigen::Vector2d{m, canvas.height - m - s},
                                                  Eigen::Vector2d{canvas.width - m - s, canvas.height - m - s},
                                                  Eigen::Vector2d{canvas.width - m - s, m},
                                                  Eigen::Vector2d{m, m}};
  std::vector<MarkerGeometry> out;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d& p = lower_left[static_cast<std::size_t>(i)];
    MarkerGeometry g;
    g.id = layout.ids[static_cast<std::size_t>(i)];
    g.corners_C = {Eigen::Vector2d{p.x(), p.y() + s}, Eigen::Vector2d{p.x() + s, p.y() + s},
                   Eigen::Vector2d{p.x() + s, p.y()}, p};
    out.push_back(g);
  }
  return out;
}

bool near_marker(const CanvasSize& canvas, const MarkerLayout& layout, const Eigen::Vector2d& p_C, double clearance) {
  for (const auto& g : canvas_marker_geometry(canvas, layout)) {
    const Eigen::Vector2d lo = g.corners_C[3], hi = g.corners_C[1];
    const double dx = std::max({lo.x() - p_C.x(), 0.0, p_C.x() - hi.x()});
    const double dy = std::max({lo.y() - p_C.y(), 0.0, p_C.y() - hi.y()});
    if (std::hypot(dx, dy) <= clearance) return true;
  }
  return false;
}

void draw_canvas_markers(Image& image, const CanvasRaster& raster, const MarkerLayout& layout) {
  if (image.width != raster.width_px || image.height != raster.height_px)
    throw InputError("canvas texture", "", "image is " + std::to_string(image.width) + "x" +
                                               std::to_string(image.height) + ", raster is " +
                                               std::to_string(raster.width_px) + "x" + std::to_string(raster.height_px));
  for_each_marker_pixel(raster, layout, [&](int u, int v, double inside, double black) {
    for (int c = 0; c < 3; ++c) image.at(u, v, c) = image.at(u, v, c) * (1.0 - inside) + (inside - black);
  });
}

void draw_canvas_markers(cv::Mat& image, const CanvasRaster& raster, const MarkerLayout& layout) {
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3 && image.channels() != 4))
    throw InputError("canvas texture", "", "must be an 8-bit image with 1, 3 or 4 channels");
  if (image.cols != raster.width_px || image.rows != raster.height_px)
    throw InputError("canvas texture", "", "image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                               ", raster is " + std::to_string(raster.width_px) + "x" +
                                               std::to_string(raster.height_px));
  const int color_channels = std::min(image.channels(), 3);
  for_each_marker_pixel(raster, layout, [&](int u, int v, double inside, double black) {
    unsigned char* px = image.ptr<unsigned char>(v) + static_cast<std::size_t>(u) * image.channels();
    for (int c = 0; c < color_channels; ++c)
      px[c] = static_cast<unsigned char>(std::lround(std::clamp(px[c] * (1.0 - inside) + 255.0 * (inside - black), 0.0, 255.0)));
  });
}

}  // namespace sfrida::sim
