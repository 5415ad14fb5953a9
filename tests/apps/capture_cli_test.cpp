// `sfrida markers` and `sfrida register` end to end: the sheet's size and
// resolution, registering the sheet and a warped, painted canvas photo, and
// bad input (docs/calibration.md#real-canvases).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <zlib.h>

#include "apps/cli_test_util.hpp"
#include "sfrida/core/image.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

std::uint32_t be32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}

double mean_abs_difference(const Image& a, const Image& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) s += std::abs(a.rgb[i] - b.rgb[i]);
  return s / static_cast<double>(a.rgb.size());
}

TEST(MarkersCli, SheetHasTheCanvasSizeAtTheGivenResolution) {
  const fs::path dir = fresh_dir("markers_sheet");
  const CliResult r = run_sfrida({"markers", "--out", (dir / "sheet.png").string(), "--dpi", "100"});
  ASSERT_EQ(r.status, 0) << r.err;
  // The scene's canvas is 254 x 203.2 mm = 10 x 8 in: 1000 x 800 px at 100 dpi.
  const Image sheet = read_image(dir / "sheet.png");
  EXPECT_EQ(sheet.width, 1000);
  EXPECT_EQ(sheet.height, 800);
  const std::string png = slurp(dir / "sheet.png");
  const std::size_t phys = png.find("pHYs");
  ASSERT_NE(phys, std::string::npos) << "the PNG carries its physical resolution";
  EXPECT_EQ(be32(png, phys + 4), 3937u) << "100 dpi = 3937 px/m";
  EXPECT_EQ(be32(png, phys + 8), 3937u);
  EXPECT_EQ(png[phys + 12], 1) << "unit: metre";
  // The printed sheet itself registers, with all four markers.
  const CliResult reg = run_sfrida({"register", "--photo", (dir / "sheet.png").string(), "--out",
                                    (dir / "registered.png").string(), "--width", "200"});
  ASSERT_EQ(reg.status, 0) << reg.err;
  EXPECT_NE(reg.out.find("4 markers"), std::string::npos) << reg.out;
}

// --pdf: one page of the canvas's size in points holding the sheet's pixels.
TEST(MarkersCli, PdfIsOnePageOfTheCanvasSizeHoldingTheSheet) {
  const fs::path dir = fresh_dir("markers_pdf");
  const CliResult r = run_sfrida({"markers", "--out", (dir / "sheet.png").string(), "--dpi", "50", "--pdf",
                                  (dir / "sheet.pdf").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string pdf = slurp(dir / "sheet.pdf");
  ASSERT_EQ(pdf.rfind("%PDF-1.4\n", 0), 0u);
  EXPECT_EQ(pdf.substr(pdf.size() - 6), "%%EOF\n");
  // 254 x 203.2 mm = 10 x 8 in = 720 x 576 pt.
  EXPECT_NE(pdf.find("/MediaBox [0 0 720 576]"), std::string::npos);
  EXPECT_NE(pdf.find("/Count 1"), std::string::npos);
  // Every xref entry points at its object, and startxref at the table.
  const std::size_t start = std::stoul(pdf.substr(pdf.rfind("startxref\n") + 10));
  ASSERT_EQ(pdf.compare(start, 5, "xref\n"), 0);
  for (int k = 1; k <= 5; ++k) {
    const std::size_t at = std::stoul(pdf.substr(start + 9 + 20 * static_cast<std::size_t>(k), 10));
    EXPECT_EQ(pdf.compare(at, 8, std::to_string(k) + " 0 obj\n"), 0) << "object " << k;
  }
  // The image stream inflates to the PNG's pixels (500 x 400 at 50 dpi).
  const std::size_t length_at = pdf.find("/FlateDecode /Length ") + 21;
  const std::size_t length = std::stoul(pdf.substr(length_at));
  const std::size_t data = pdf.find("stream\n", length_at) + 7;
  const Image sheet = read_image(dir / "sheet.png");
  ASSERT_EQ(sheet.width, 500);
  std::vector<unsigned char> pixels(static_cast<std::size_t>(sheet.width) * sheet.height * 3);
  uLongf size = static_cast<uLongf>(pixels.size());
  ASSERT_EQ(uncompress(pixels.data(), &size, reinterpret_cast<const Bytef*>(pdf.data() + data), static_cast<uLong>(length)),
            Z_OK);
  ASSERT_EQ(size, pixels.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < pixels.size(); ++i)
    differ += pixels[i] != static_cast<unsigned char>(std::lround(sheet.rgb[i] * 255.0));
  EXPECT_EQ(differ, 0u);
  // Same command, same bytes.
  ASSERT_EQ(run_sfrida({"markers", "--out", (dir / "again.png").string(), "--dpi", "50", "--pdf",
                        (dir / "again.pdf").string()}).status, 0);
  EXPECT_EQ(slurp(dir / "again.pdf"), pdf);
}

TEST(RegisterCli, AWarpedPhotoOfAPaintedCanvasComesBackSquareOn) {
  const fs::path dir = fresh_dir("register_warped");
  ASSERT_EQ(run_sfrida({"markers", "--out", (dir / "sheet.png").string(), "--dpi", "80", "--quiet"}).status, 0);
  // "Paint" on the sheet, away from the markers: two coloured shapes.
  cv::Mat canvas = cv::imread((dir / "sheet.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(canvas.empty());
  cv::rectangle(canvas, {200, 150}, {420, 330}, cv::Scalar(40, 60, 200), cv::FILLED);
  cv::circle(canvas, {600, 380}, 90, cv::Scalar(190, 120, 20), cv::FILLED);
  cv::imwrite((dir / "painted.png").string(), canvas);
  // A camera off to one side: a perspective warp onto a larger, grey photo.
  const float w = static_cast<float>(canvas.cols), h = static_cast<float>(canvas.rows);
  const cv::Point2f from[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  const cv::Point2f to[4] = {{140, 90}, {980, 160}, {930, 760}, {110, 700}};
  cv::Mat photo;
  cv::warpPerspective(canvas, photo, cv::getPerspectiveTransform(from, to), {1100, 850}, cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(90, 90, 90));
  cv::imwrite((dir / "photo.png").string(), photo);

  const CliResult r = run_sfrida({"register", "--photo", (dir / "photo.png").string(), "--out",
                                  (dir / "registered.png").string(), "--width", "200"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Image registered = read_image(dir / "registered.png");
  const Image truth = read_image(dir / "painted.png", registered.width, registered.height);
  EXPECT_EQ(registered.width, 200);
  EXPECT_EQ(registered.height, 160);
  // Against the unwarped canvas at the same raster: the same picture, up to
  // resampling (the measured difference is 0.011; a photo registered
  // upside down or shifted by a marker's width is above 0.05).
  EXPECT_LT(mean_abs_difference(registered, truth), 0.025);
  // The rectangle's centre is red, the circle's blue, where they were painted.
  const Rgb red = registered.pixel(static_cast<int>(310 * 200.0 / canvas.cols), static_cast<int>(240 * 160.0 / canvas.rows));
  const Rgb blue = registered.pixel(static_cast<int>(600 * 200.0 / canvas.cols), static_cast<int>(380 * 160.0 / canvas.rows));
  EXPECT_GT(red.r, 0.6);
  EXPECT_LT(red.b, 0.3);
  EXPECT_GT(blue.b, 0.6);
  EXPECT_LT(blue.r, 0.3);
}

TEST(RegisterCli, APhotoWithoutMarkersEndsWithExit2NamingIt) {
  const fs::path dir = fresh_dir("register_nomarkers");
  const std::string photo = source_path("assets/targets/sunset.png").string();
  const CliResult r = run_sfrida({"register", "--photo", photo, "--out", (dir / "r.png").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(photo), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("of the 4 canvas markers"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "r.png")) << "no output on bad input";
}

TEST(CaptureCli, BadOptionsEndWithExit2) {
  const fs::path dir = fresh_dir("capture_bad");
  const CliResult dpi = run_sfrida({"markers", "--out", (dir / "s.png").string(), "--dpi", "0"});
  EXPECT_EQ(dpi.status, 2);
  EXPECT_NE(dpi.err.find("--dpi"), std::string::npos) << dpi.err;
  EXPECT_FALSE(fs::exists(dir / "s.png"));
  const CliResult missing = run_sfrida({"register", "--photo", (dir / "nope.png").string(), "--out", (dir / "r.png").string()});
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("nope.png"), std::string::npos) << missing.err;
  const CliResult width = run_sfrida({"register", "--photo", (dir / "nope.png").string(), "--out",
                                      (dir / "r.png").string(), "--width", "3"});
  EXPECT_EQ(width.status, 2);
  EXPECT_NE(width.err.find("--width"), std::string::npos) << width.err;
}

}  // namespace
}  // namespace sfrida::test
