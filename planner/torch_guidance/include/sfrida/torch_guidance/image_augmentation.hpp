#pragma once
/// FRIDA's augmentations of an image encoder's input (docs/plugins.md#augmentations):
/// each of N views is a random perspective warp (after torchvision's
/// RandomPerspective, distortion_scale 0.5, fill white) followed by a random
/// crop resized back to the encoder's input (after RandomResizedCrop, area
/// 0.7..0.9, aspect 3/4..4/3). The views are drawn from a key, so the same
/// seed and painting give the same views; the warp itself is applied in
/// torch (grid_sample), so the gradient flows through it. No libtorch here.
#include <array>
#include <cstdint>
#include <vector>

#include "sfrida/core/image.hpp"
#include "sfrida/core/range.hpp"

namespace sfrida::planner {

/// Which views a painting gets.
enum class AugmentationDraw {
  per_painting,  ///< new views for every painting (keyed by its pixels and the seed): FRIDA's fresh draw each step
  fixed,         ///< the same views for every painting (keyed by the seed alone): for gradient checks
};

struct ImageAugmentation {
  int views{0};            ///< N; 0: the painting as it is, one view, no warp
  std::uint64_t seed{0};   ///< the run's seed
  AugmentationDraw draw{AugmentationDraw::per_painting};
};

struct AugmentationLimits {
  static constexpr Range views{0, 64};  ///< --augs
};

/// One view, in normalised coordinates [0, 1]^2 of the encoder's input (0
/// and 1 are the outer pixel edges; x right, y down).
struct AugmentedView {
  /// Where the perspective warp moves the source's corners (top left, top
  /// right, bottom right, bottom left): each at most 0.25 inward per axis.
  std::array<std::array<double, 2>, 4> corners{};
  /// The crop of the warped image, resized to the whole view: origin and size.
  double crop_x{}, crop_y{}, crop_w{1.0}, crop_h{1.0};
  /// View position -> source position: the row-major 3 x 3 homography of
  /// the crop followed by the inverse warp.
  std::array<double, 9> to_source{};
};

/// The key the views of `painting` are drawn from under `augmentation`.
std::uint64_t augmentation_key(const Image& painting, const ImageAugmentation& augmentation);

/// `count` views drawn from `key` (the same key, the same views).
std::vector<AugmentedView> draw_views(int count, std::uint64_t key, int width, int height);

/// torch's grid_sample grid for `view` at width x height (align_corners =
/// false): height x width x 2 values (x, y) in [-1, 1] inside the source.
std::vector<double> sampling_grid(const AugmentedView& view, int width, int height);

}  // namespace sfrida::planner
