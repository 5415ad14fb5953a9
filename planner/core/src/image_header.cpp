#include "image_header.hpp"

#include <cctype>
#include <cstddef>
#include <cstdlib>

namespace sfrida {
namespace {

/// Unsigned integer of `n` bytes at `at`, big- or little-endian; nullopt past the end.
std::optional<std::uint32_t> uint_at(std::string_view b, std::size_t at, int n, bool big_endian) {
  if (at + static_cast<std::size_t>(n) > b.size()) return std::nullopt;
  std::uint32_t v = 0;
  for (int i = 0; i < n; ++i) {
    const auto byte = static_cast<unsigned char>(b[at + static_cast<std::size_t>(big_endian ? i : n - 1 - i)]);
    v = (v << 8) | byte;
  }
  return v;
}

std::optional<ImageHeaderSize> from(std::optional<std::uint32_t> w, std::optional<std::uint32_t> h) {
  if (!w || !h) return std::nullopt;
  return ImageHeaderSize{*w, *h};
}

// PNG: the IHDR chunk comes first (PNG spec, 5.2 and 11.2.2).
std::optional<ImageHeaderSize> png_size(std::string_view b) {
  if (b.size() < 16 || b.substr(12, 4) != "IHDR") return std::nullopt;  // a file cut inside the signature or chunk header
  return from(uint_at(b, 16, 4, true), uint_at(b, 20, 4, true));
}

// JPEG: the first start-of-frame segment (ITU T.81, B.2.2) carries the size;
// segments before it are skipped by their length.
std::optional<ImageHeaderSize> jpeg_size(std::string_view b) {
  std::size_t at = 2;
  while (at + 4 <= b.size()) {
    if (static_cast<unsigned char>(b[at]) != 0xFF) return std::nullopt;
    const auto marker = static_cast<unsigned char>(b[at + 1]);
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
      at += 2;
      continue;
    }
    if (marker == 0xDA || marker == 0xD9) return std::nullopt;  // scan or end before any frame
    const bool frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) return from(uint_at(b, at + 7, 2, true), uint_at(b, at + 5, 2, true));
    const auto length = uint_at(b, at + 2, 2, true);
    if (!length || *length < 2) return std::nullopt;
    at += 2 + *length;
  }
  return std::nullopt;
}

// BMP: BITMAPCOREHEADER (12 bytes) has 16-bit sides, the later headers signed
// 32-bit ones (a negative height is a top-down bitmap).
std::optional<ImageHeaderSize> bmp_size(std::string_view b) {
  const auto header = uint_at(b, 14, 4, false);
  if (!header) return std::nullopt;
  if (*header == 12) return from(uint_at(b, 18, 2, false), uint_at(b, 20, 2, false));
  const auto w = uint_at(b, 18, 4, false), h = uint_at(b, 22, 4, false);
  if (!w || !h) return std::nullopt;
  auto magnitude = [](std::uint32_t v) { return std::abs(static_cast<std::int64_t>(static_cast<std::int32_t>(v))); };
  return ImageHeaderSize{magnitude(*w), magnitude(*h)};
}

// PNM (P1-P6): "Pn", then width and height as decimal tokens between
// whitespace and #-comments (netpbm's pnm format).
std::optional<ImageHeaderSize> pnm_size(std::string_view b) {
  std::size_t at = 2;
  auto token = [&]() -> std::optional<std::int64_t> {
    while (at < b.size()) {
      if (b[at] == '#') {
        while (at < b.size() && b[at] != '\n' && b[at] != '\r') ++at;
      } else if (std::isspace(static_cast<unsigned char>(b[at]))) {
        ++at;
      } else {
        break;
      }
    }
    std::int64_t v = 0;
    const std::size_t start = at;
    while (at < b.size() && std::isdigit(static_cast<unsigned char>(b[at])) && at - start < 12) v = 10 * v + (b[at++] - '0');
    if (at == start) return std::nullopt;
    return v;
  };
  const auto w = token();
  const auto h = w ? token() : std::nullopt;
  if (!w || !h) return std::nullopt;
  return ImageHeaderSize{*w, *h};
}

// TIFF: tags 256 (ImageWidth) and 257 (ImageLength), SHORT or LONG, in the
// first IFD (TIFF 6.0, section 2), which is the page OpenCV decodes; and the
// strip (278 RowsPerStrip) or tile (322 TileWidth, 323 TileLength) the
// decoder buffers, which a header may make far larger than the image.
std::optional<ImageHeaderSize> tiff_size(std::string_view b) {
  const bool big = b[0] == 'M';
  const auto ifd = uint_at(b, 4, 4, big);
  if (!ifd) return std::nullopt;
  const auto count = uint_at(b, *ifd, 2, big);
  if (!count) return std::nullopt;
  std::optional<std::uint32_t> w, h, rows_per_strip, tile_w, tile_h;
  for (std::uint32_t i = 0; i < *count; ++i) {
    const std::size_t entry = *ifd + 2 + 12 * static_cast<std::size_t>(i);
    const auto tag = uint_at(b, entry, 2, big), type = uint_at(b, entry + 2, 2, big);
    if (!tag || !type) return std::nullopt;
    std::optional<std::uint32_t>* field = *tag == 256   ? &w
                                          : *tag == 257 ? &h
                                          : *tag == 278 ? &rows_per_strip
                                          : *tag == 322 ? &tile_w
                                          : *tag == 323 ? &tile_h
                                                        : nullptr;
    if (field == nullptr) continue;
    std::optional<std::uint32_t> value;
    if (*type == 3) value = uint_at(b, entry + 8, 2, big);
    if (*type == 4) value = uint_at(b, entry + 8, 4, big);
    // A tag given twice (malformed: TIFF 6.0 orders the tags): the decoder
    // may take either value, so the caps are checked against the larger
    // (fuzz_image found a second, small ImageWidth that hid the strip buffer
    // of the first from this reader, while OpenCV took the first).
    if (value) *field = field->has_value() ? std::max(**field, *value) : *value;
  }
  auto size = from(w, h);
  if (!size) return std::nullopt;
  constexpr std::uint32_t kOneStrip = 0xFFFFFFFF;  // RowsPerStrip's default: the whole image
  std::int64_t buffer = 0;
  if (tile_w && tile_h) buffer = std::int64_t{*tile_w} * *tile_h;
  else if (rows_per_strip && *rows_per_strip != kOneStrip) buffer = size->width * std::int64_t{*rows_per_strip};
  if (buffer > size->width * size->height) size->decode_buffer_px = buffer;
  return size;
}

}  // namespace

std::optional<ImageHeaderSize> image_header_size(std::string_view b) {
  if (b.size() >= 8 && b.substr(0, 8) == std::string_view("\x89PNG\r\n\x1a\n", 8)) return png_size(b);
  if (b.size() >= 3 && b.substr(0, 3) == "\xFF\xD8\xFF") return jpeg_size(b);
  if (b.size() >= 2 && b.substr(0, 2) == "BM") return bmp_size(b);
  if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6') return pnm_size(b);
  if (b.size() >= 4 && (b.substr(0, 4) == std::string_view("II*\0", 4) || b.substr(0, 4) == std::string_view("MM\0*", 4)))
    return tiff_size(b);
  return std::nullopt;
}

}  // namespace sfrida
