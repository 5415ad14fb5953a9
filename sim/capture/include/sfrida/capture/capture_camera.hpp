#pragma once
/// A pinhole camera over the canvas plane, for synthetic photographs of a
/// canvas texture (tests of the registration, the model painter). The twin's
/// own top camera is rendered by MuJoCo instead.
#include <cstdint>

#include <Eigen/Core>

#include "sfrida/core/canvas.hpp"
#include "sfrida/core/image.hpp"

namespace sfrida::sim {

/// Camera centre and aim in frame C, roll about the optical axis, focal length.
struct PinholeCamera {
  Eigen::Vector3d centre_C{0.127, 0.1016, 0.35};  ///< [m]
  Eigen::Vector3d target_C{0.127, 0.1016, 0.0};   ///< the point it looks at [m]
  double roll{};                                  ///< [rad]
  double focal_px{800.0};                         ///< focal length [px]
  int width{800}, height{600};                    ///< photo size [px]
};

/// Homography from points (x, y) of the canvas plane [m] to continuous photo
/// pixels (pixel i's centre at i + 0.5).
Eigen::Matrix3d photo_from_canvas(const PinholeCamera& camera);

/// Photographs a canvas texture laid over `texture_raster`: warped at twice the
/// sensor resolution and area-averaged, a slight blur, Gaussian noise of
/// `noise` (sRGB units, seeded); a dark table around the canvas.
Image photograph_texture(const Image& texture, const CanvasRaster& texture_raster, const PinholeCamera& camera,
                         double noise = 0.01, std::uint64_t seed = 1);

}  // namespace sfrida::sim
