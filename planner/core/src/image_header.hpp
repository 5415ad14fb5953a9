#pragma once
/// The pixel size an image file states in its header, read before anything is
/// decoded, so that an absurd size is refused before OpenCV allocates it
/// (docs/reliability.md#fuzzing).
#include <cstdint>
#include <optional>
#include <string_view>

namespace sfrida {

/// The largest image read_image accepts: 32768 px a side and 2^25 px in all
/// (an 8K frame, 7680 x 4320, fits; as doubles it takes 805 MB). The size is
/// read from the header before decoding, so a 10^6 x 10^6 image is refused
/// without allocating it.
inline constexpr std::int64_t kMaxImageSide = 32768;
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{1} << 25;

struct ImageHeaderSize {
  std::int64_t width{}, height{};
  /// Pixels of the buffer the decoder allocates per strip or tile, where the
  /// header makes it larger than the image (a TIFF whose RowsPerStrip or tile
  /// exceeds it: OpenCV 4.6 allocates RowsPerStrip x width); 0 otherwise.
  std::int64_t decode_buffer_px{0};
};

/// Width and height from the header of a PNG, JPEG, BMP, PNM (P1-P6) or TIFF
/// file; nullopt for any other format or a header that does not state them.
std::optional<ImageHeaderSize> image_header_size(std::string_view bytes);

}  // namespace sfrida
