#include "sfrida/core/image.hpp"


#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"
#include "image_header.hpp"

namespace sfrida {
namespace {

Image from_bgr8(const cv::Mat& bgr) {
  Image img(bgr.cols, bgr.rows);
  for (int v = 0; v < bgr.rows; ++v)
    for (int u = 0; u < bgr.cols; ++u) {
      const auto& p = bgr.at<cv::Vec3b>(v, u);
      img.at(u, v, 0) = p[2] / 255.0;
      img.at(u, v, 1) = p[1] / 255.0;
      img.at(u, v, 2) = p[0] / 255.0;
    }
  return img;
}

cv::Mat to_rgb64(const Image& img) {
  cv::Mat m(img.height, img.width, CV_64FC3);
  std::copy(img.rgb.begin(), img.rgb.end(), m.ptr<double>());
  return m;
}

}  // namespace

Image::Image(int w, int h, const Rgb& fill) : width(w), height(h), rgb(3 * static_cast<std::size_t>(w) * h) {
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill.r;
    rgb[i + 1] = fill.g;
    rgb[i + 2] = fill.b;
  }
}

namespace {

/// Refuses what read_image cannot trust to decode within bounds: a format
/// whose header does not state the size, or a size over the caps.
void check_header_size(const std::filesystem::path& path, std::string_view bytes) {
  const auto size = image_header_size(bytes);
  if (!size) throw InputError(path.string(), "", "not a readable image (PNG, JPEG, BMP, PPM, TIFF)");
  if (size->width < 1 || size->height < 1 || size->width > kMaxImageSide || size->height > kMaxImageSide ||
      size->width * size->height > kMaxImagePixels)
    throw InputError(path.string(), "", "image of " + std::to_string(size->width) + " x " + std::to_string(size->height) +
                                            " px: must be at least 1 x 1, at most " + std::to_string(kMaxImageSide) +
                                            " px a side and " + std::to_string(kMaxImagePixels) + " px in all");
  if (size->decode_buffer_px > kMaxImagePixels)
    throw InputError(path.string(), "", "TIFF strips or tiles of " + std::to_string(size->decode_buffer_px) +
                                            " px (RowsPerStrip or the tile size): at most " +
                                            std::to_string(kMaxImagePixels) + " px each");
}

}  // namespace

Image read_image(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  check_header_size(path, bytes);
  std::vector<unsigned char> buf(bytes.begin(), bytes.end());
  cv::Mat m;
  try {
    m = cv::imdecode(buf, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    m = cv::Mat();
  }
  if (m.empty()) throw InputError(path.string(), "", "not a readable image (PNG, JPEG, BMP, PPM, TIFF)");
  // The header's size is what was checked; a decoder that disagrees with it is not trusted either.
  if (static_cast<std::int64_t>(m.cols) * m.rows > kMaxImagePixels)
    throw InputError(path.string(), "", "decodes to more than " + std::to_string(kMaxImagePixels) + " px");
  return from_bgr8(m);
}

Image read_image(const std::filesystem::path& path, int width, int height) {
  return resize_area(read_image(path), width, height);
}

Image resize_area(const Image& image, int width, int height) {
  if (image.width == width && image.height == height) return image;
  cv::Mat out;
  cv::resize(to_rgb64(image), out, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  Image img(width, height);
  std::copy(out.ptr<double>(), out.ptr<double>() + img.rgb.size(), img.rgb.begin());
  for (double& c : img.rgb) c = std::clamp(c, 0.0, 1.0);
  return img;
}

std::vector<unsigned char> encode_png(const Image& img) {
  cv::Mat bgr(img.height, img.width, CV_8UC3);
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) {
      auto q = [&](int c) {
        return static_cast<unsigned char>(std::lround(std::clamp(img.at(u, v, c), 0.0, 1.0) * 255.0));
      };
      bgr.at<cv::Vec3b>(v, u) = cv::Vec3b(q(2), q(1), q(0));
    }
  std::vector<unsigned char> buf;
  cv::imencode(".png", bgr, buf);
  return buf;
}

void write_png(const std::filesystem::path& path, const Image& image) {
  const auto buf = encode_png(image);
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

Image tile_images(std::span<const Image* const> cells, int columns, int gap) {
  if (cells.empty() || columns < 1 || gap < 0) throw std::invalid_argument("tile_images: no cells, columns < 1 or gap < 0");
  const int w = cells.front()->width, h = cells.front()->height;
  for (const Image* c : cells)
    if (c->width != w || c->height != h) throw std::invalid_argument("tile_images: the cells differ in size");
  const int n = static_cast<int>(cells.size());
  const int cols = std::min(columns, n), rows = (n + columns - 1) / columns;
  Image out(cols * w + (cols - 1) * gap, rows * h + (rows - 1) * gap);
  for (int k = 0; k < n; ++k) {
    const int u0 = (k % columns) * (w + gap), v0 = (k / columns) * (h + gap);
    for (int v = 0; v < h; ++v)
      std::copy_n(&cells[static_cast<std::size_t>(k)]->rgb[3 * static_cast<std::size_t>(v) * w], 3 * static_cast<std::size_t>(w),
                  &out.rgb[3 * (static_cast<std::size_t>(v0 + v) * out.width + u0)]);
  }
  return out;
}

}  // namespace sfrida
