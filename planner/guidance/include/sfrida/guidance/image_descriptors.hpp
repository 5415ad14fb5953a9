#pragma once
/// Differentiable global descriptors of a painting: lightness, contrast,
/// chroma, hue, edge density, large-scale contrast, stroke orientation and
/// stroke continuity (orientation coherence).
/// The sound encoder, the emotion model and the text term read these.
#include <array>
#include <span>
#include <string_view>

#include "sfrida/core/image.hpp"
#include "sfrida/guidance/lab_image.hpp"

namespace sfrida::planner {

/// Index of each descriptor in ImageDescriptors::values.
enum class Descriptor : int {
  mean_lightness,   ///< mean L* [0, 100]
  lightness_std,    ///< std of L* (global contrast)
  mean_chroma,      ///< mean C*ab (saturation)
  mean_a,           ///< mean a* (green - / red +)
  mean_b,           ///< mean b* (blue - / yellow +)
  edge_density,     ///< mean |grad L*| scaled to a 256-px-wide raster (total variation per 256 px)
  coarse_contrast,  ///< std of L* over blocks of 1/16 of the width (size of shapes)
  diagonality,      ///< share of edge energy at oblique orientations, 0 (axis-aligned) .. 1
  hue_red,          ///< chroma-weighted membership of red hues, 0..1
  hue_yellow,       ///< ... of yellow/orange hues
  hue_green,        ///< ... of green hues
  hue_blue,         ///< ... of blue hues
  hue_purple,       ///< ... of purple/magenta hues
  horizontality,    ///< (sum gy^2 - sum gx^2) / sum |g|^2: +1 horizontal strokes, -1 vertical ones
  coherence,        ///< orientation coherence of the edges within blocks of 1/16 of the width, 0 (crossing,
                    ///< broken, short strokes) .. 1 (long, smooth, parallel strokes); edge-energy weighted
  count
};
inline constexpr int kDescriptorCount = static_cast<int>(Descriptor::count);

/// Stable names (JSON keys), in Descriptor order.
std::string_view descriptor_name(Descriptor d);

struct ImageDescriptors {
  std::array<double, kDescriptorCount> values{};
  double operator[](Descriptor d) const { return values[static_cast<int>(d)]; }
};

/// Descriptors of an image already converted to Lab.
ImageDescriptors compute_descriptors(const LabImage& lab);
/// Descriptors of an image's analysis frame (the image area-averaged to
/// 128..255 px wide, as the guidance terms see it; docs/guidance.md).
ImageDescriptors compute_descriptors(const Image& image);

/// Backward pass: adds `scale` * sum_k d_values[k] * d(descriptor k)/d(rgb)
/// into `grad_rgb` (Image::rgb layout).
void descriptors_backward(const LabImage& lab, std::span<const double, kDescriptorCount> d_values, double scale,
                          std::span<double> grad_rgb);

}  // namespace sfrida::planner
