#pragma once
/// Registration of a canvas photograph: find the corner markers, fit the
/// homography from photo pixels to canvas frame C, and warp the photo to the
/// planner's raster. Works for any camera that sees the canvas (tilted,
/// shifted, any focal length), as a real camera would need.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sfrida/core/canvas.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/capture/markers.hpp"

namespace sfrida::sim {

struct RegistrationOptions {
  MarkerLayout markers{};
  int min_markers{2};  ///< fewer markers found is an InputError (2..4)
};

/// A fitted photo -> canvas mapping.
struct Registration {
  /// Homography from continuous photo pixels (pixel i's centre at i + 0.5,
  /// v down) to points in frame C [m] (homogeneous, up to scale).
  Eigen::Matrix3d H_C_photo{Eigen::Matrix3d::Identity()};
  std::vector<int> marker_ids{};  ///< the markers used, ascending
  double rms_residual{};          ///< RMS of the fit over the marker corners [m]

  /// Continuous photo pixel -> point in C [m].
  Eigen::Vector2d to_canvas(const Eigen::Vector2d& uv_photo) const;
};

/// Finds the markers in `photo` and fits H_C_photo by least squares over
/// their corners (refined to sub-pixel). `what` names the photo in errors.
/// Throws InputError when fewer than options.min_markers markers are found.
Registration estimate_registration(const Image& photo, const CanvasSize& canvas, const RegistrationOptions& options = {},
                                   const std::string& what = "photo");

/// The same for a picture that may or may not be a photo of the canvas:
/// nullopt when it shows none of the canvas markers (a plain image), the
/// registration when it shows enough; InputError when it shows some, but
/// fewer than options.min_markers.
std::optional<Registration> registration_if_marked(const Image& photo, const CanvasSize& canvas,
                                                   const RegistrationOptions& options = {},
                                                   const std::string& what = "photo");

/// The photo resampled onto `raster` (bilinear on a finer raster, then an
/// area filter, so a large photo does not alias). Points outside the photo
/// repeat its border.
Image warp_to_raster(const Image& photo, const Registration& registration, const CanvasRaster& raster);

/// estimate_registration() then warp_to_raster().
Image register_photo(const Image& photo, const CanvasRaster& raster, const RegistrationOptions& options = {},
                     const std::string& what = "photo");

}  // namespace sfrida::sim
