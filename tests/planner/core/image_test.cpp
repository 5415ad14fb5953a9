#include "sfrida/core/image.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "sfrida/core/error.hpp"

namespace sfrida {
namespace {

TEST(Image, TilesCellsInRowsWithAWhiteGap) {
  const Image red(2, 1, {1.0, 0.0, 0.0}), blue(2, 1, {0.0, 0.0, 1.0}), green(2, 1, {0.0, 1.0, 0.0});
  const Image* cells[] = {&red, &blue, &green};
  const Image t = tile_images(cells, 2, 1);
  ASSERT_EQ(t.width, 5);   // two cells of 2 and a 1 px gap
  ASSERT_EQ(t.height, 3);  // two rows of 1 and a gap
  auto px = [&](int u, int v) { return Rgb{t.rgb[3 * (v * t.width + u)], t.rgb[3 * (v * t.width + u) + 1], t.rgb[3 * (v * t.width + u) + 2]}; };
  EXPECT_EQ(px(1, 0), (Rgb{1.0, 0.0, 0.0}));
  EXPECT_EQ(px(2, 0), (Rgb{1.0, 1.0, 1.0}));  // the gap
  EXPECT_EQ(px(3, 0), (Rgb{0.0, 0.0, 1.0}));
  EXPECT_EQ(px(0, 2), (Rgb{0.0, 1.0, 0.0}));
  EXPECT_EQ(px(4, 2), (Rgb{1.0, 1.0, 1.0}));  // no fourth cell
  const Image other(3, 1);
  const Image* mixed[] = {&red, &other};
  EXPECT_THROW(tile_images(mixed, 2), std::invalid_argument);
}

std::filesystem::path temp_file(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("sfrida_image_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string big_endian32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

/// What read_image says about the file, or "" when it reads it.
std::string input_error_of(const std::filesystem::path& path) {
  try {
    (void)read_image(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Image, ReadsEveryFormatItNamesAtItsOwnSize) {
  cv::Mat bgr(3, 5, CV_8UC3, cv::Scalar(10, 200, 40));  // 5 wide, 3 high
  for (const std::string ext : {".png", ".jpg", ".bmp", ".ppm", ".tiff"}) {
    const auto path = temp_file("small" + ext);
    ASSERT_TRUE(cv::imwrite(path.string(), bgr)) << ext;
    const Image img = read_image(path);
    EXPECT_EQ(img.width, 5) << ext;
    EXPECT_EQ(img.height, 3) << ext;
    EXPECT_NEAR(img.at(4, 2, 1), 200 / 255.0, 0.02) << ext;  // green, JPEG within its loss
  }
}

TEST(Image, RefusesAnAbsurdSizeFromTheHeaderBeforeDecoding) {
  // A PNG whose IHDR claims 10^6 x 10^6 px (no data follows: the size alone is refused).
  const auto png = temp_file("huge.png");
  write_bytes(png, std::string("\x89PNG\r\n\x1a\n", 8) + big_endian32(13) + "IHDR" + big_endian32(1000000) + big_endian32(1000000) +
                       std::string("\x08\x02\x00\x00\x00", 5) + big_endian32(0));
  EXPECT_NE(input_error_of(png).find("image of 1000000 x 1000000 px: must be at least 1 x 1, at most 32768 px a side"),
            std::string::npos)
      << input_error_of(png);
  // Each side within the cap, the product not.
  const auto ppm = temp_file("wide.ppm");
  write_bytes(ppm, "P6\n# a comment\n30000 30000\n255\n");
  EXPECT_NE(input_error_of(ppm).find("image of 30000 x 30000 px"), std::string::npos) << input_error_of(ppm);
  const auto zero = temp_file("zero.ppm");
  write_bytes(zero, "P6 0 4 255\n");
  EXPECT_NE(input_error_of(zero).find("image of 0 x 4 px"), std::string::npos) << input_error_of(zero);
  // Cut inside the first chunk's header (fuzz_image found this one: the
  // header parser read past the end and threw std::out_of_range).
  const auto cut = temp_file("cut.png");
  write_bytes(cut, std::string("\x89PNG\r\n\x1a\n\0\0;", 11));
  EXPECT_NE(input_error_of(cut).find("cut.png"), std::string::npos) << input_error_of(cut);
  // A 189 x 4 TIFF whose RowsPerStrip (1507759) makes OpenCV 4.6 allocate a
  // 1.1 GB strip buffer (fuzz_image found it).
  const auto le16 = [](std::uint32_t v) { return std::string{static_cast<char>(v), static_cast<char>(v >> 8)}; };
  const auto le32 = [&](std::uint32_t v) { return le16(v & 0xFFFF) + le16(v >> 16); };
  const auto entry = [&](std::uint32_t tag, std::uint32_t value) { return le16(tag) + le16(4) + le32(1) + le32(value); };
  const auto strips = temp_file("strips.tiff");
  write_bytes(strips, std::string("II*\0", 4) + le32(8) + le16(3) + entry(256, 189) + entry(257, 4) +
                          entry(278, 1507759) + le32(0));
  EXPECT_NE(input_error_of(strips).find("TIFF strips or tiles of 284966451 px"), std::string::npos)
      << input_error_of(strips);
  // The same with a second ImageWidth of 2 after the others: this reader took
  // the last (2 x 4, strips of 3 Mpx, within the caps), OpenCV the first, and
  // allocated the 1.1 GB (fuzz_image found it). A tag given twice is checked
  // at its larger value.
  const auto twice = temp_file("twice.tiff");
  write_bytes(twice, std::string("II*\0", 4) + le32(8) + le16(4) + entry(256, 189) + entry(257, 4) +
                         entry(278, 1507759) + entry(256, 2) + le32(0));
  EXPECT_NE(input_error_of(twice).find("TIFF strips or tiles of 284966451 px"), std::string::npos)
      << input_error_of(twice);
  const auto other = temp_file("other.gif");
  write_bytes(other, "GIF89a");
  EXPECT_NE(input_error_of(other).find("not a readable image"), std::string::npos) << input_error_of(other);
}

}  // namespace
}  // namespace sfrida
