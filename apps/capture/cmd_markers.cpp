// `sfrida markers`: the canvas's marker sheet at true size, to print and tape
// onto a real canvas. `sfrida register`: any photo of such a canvas onto the
// planner's raster (docs/calibration.md#real-canvases).
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <zlib.h>

#include "capture/image_pdf.hpp"
#include "common/cli_common.hpp"
#include "common/commands.hpp"
#include "sfrida/capture/markers.hpp"
#include "sfrida/capture/registration.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/canvas.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/core/range.hpp"
#include "sfrida/robot/robot_model.hpp"
#include "sfrida/robot/scene_layout.hpp"

namespace sfrida::app {
namespace {

namespace fs = std::filesystem;

constexpr double kMetresPerInch = 0.0254;
constexpr Range kDpi{50.0, 1200.0, false};
constexpr Range kRasterWidth{16.0, 4096.0, false};

CanvasSize scene_canvas(const std::string& models) {
  const fs::path dir = models.empty() ? sim::find_models_dir() : fs::path(models);
  return sim::read_scene_layout(dir / "scene.json").canvas.size;
}

void put_be32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<unsigned char>(v >> s));
}

// The PNG with a pHYs chunk (pixels per metre) after IHDR, so a printer
// prints it at true size (PNG spec 11.3.5.3; the CRC is zlib's crc32).
std::vector<unsigned char> with_physical_size(std::vector<unsigned char> png, double pixels_per_metre) {
  constexpr std::size_t kIhdrEnd = 8 + 4 + 4 + 13 + 4;  // signature, length, type, data, CRC
  std::vector<unsigned char> chunk;
  put_be32(chunk, 9);
  const std::size_t type_at = chunk.size();
  for (const char c : {'p', 'H', 'Y', 's'}) chunk.push_back(static_cast<unsigned char>(c));
  const auto ppm = static_cast<std::uint32_t>(std::lround(pixels_per_metre));
  put_be32(chunk, ppm);
  put_be32(chunk, ppm);
  chunk.push_back(1);  // unit: metre
  const uLong crc = crc32(0L, chunk.data() + type_at, static_cast<uInt>(chunk.size() - type_at));
  put_be32(chunk, static_cast<std::uint32_t>(crc));
  png.insert(png.begin() + kIhdrEnd, chunk.begin(), chunk.end());
  return png;
}

struct MarkersCli {
  std::string out, pdf, models;
  double dpi{300.0};
  bool quiet{false};
};

void run_markers(const MarkersCli& c) {
  require_in_range(c.dpi, kDpi, "sfrida markers", "--dpi");
  if (c.out.empty()) throw InputError("sfrida markers", "--out = \"\"", "must name a PNG file");
  const CanvasSize canvas = scene_canvas(c.models);
  const int width_px = static_cast<int>(std::lround(canvas.width / kMetresPerInch * c.dpi));
  const CanvasRaster raster = CanvasRaster::with_width(canvas, width_px);
  Image sheet(raster.width_px, raster.height_px);
  sim::draw_canvas_markers(sheet, raster);
  // A light outline of the canvas edge, to line the sheet up with the canvas.
  for (int u = 0; u < sheet.width; ++u)
    for (const int v : {0, sheet.height - 1})
      for (int ch = 0; ch < 3; ++ch) sheet.at(u, v, ch) = 0.75;
  for (int v = 0; v < sheet.height; ++v)
    for (const int u : {0, sheet.width - 1})
      for (int ch = 0; ch < 3; ++ch) sheet.at(u, v, ch) = 0.75;
  const auto png = with_physical_size(encode_png(sheet), raster.width_px / canvas.width);
  write_file_atomic(c.out, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  constexpr double kPointsPerMetre = 72.0 / kMetresPerInch;
  if (!c.pdf.empty()) write_file_atomic(c.pdf, image_pdf(sheet, canvas.width * kPointsPerMetre, canvas.height * kPointsPerMetre));
  if (!c.quiet)
    std::cout << "markers: " << raster.width_px << " x " << raster.height_px << " px at " << format_number(c.dpi)
              << " dpi = " << format_number(canvas.width * 1e3) << " x " << format_number(canvas.height * 1e3)
              << " mm (print at 100%, no scaling); wrote " << c.out << (c.pdf.empty() ? "" : " and " + c.pdf) << "\n";
}

struct RegisterCli {
  std::string photo, out, models;
  long long width{256};
  bool quiet{false};
};

void run_register(const RegisterCli& c) {
  require_integer_in_range(c.width, kRasterWidth, "sfrida register", "--width");
  if (c.out.empty()) throw InputError("sfrida register", "--out = \"\"", "must name a PNG file");
  const CanvasSize canvas = scene_canvas(c.models);
  const Image photo = read_image(c.photo);
  const CanvasRaster raster = CanvasRaster::with_width(canvas, static_cast<int>(c.width));
  const sim::Registration reg = sim::estimate_registration(photo, canvas, {}, c.photo);
  write_png(c.out, sim::warp_to_raster(photo, reg, raster));
  if (!c.quiet)
    std::cout << "register: " << reg.marker_ids.size() << " markers, RMS " << format_fixed(reg.rms_residual * 1e3, 3)
              << " mm; " << raster.width_px << " x " << raster.height_px << " px; wrote " << c.out << "\n";
}

}  // namespace

void add_capture_commands(CLI::App& app) {
  auto m = std::make_shared<MarkersCli>();
  auto* mc = app.add_subcommand(
      "markers",
      "The canvas's ArUco marker sheet at true size (a PNG carrying its resolution): print it at 100% and\n"
      "tape it onto a real canvas, so photos of that canvas register (sfrida register, --init).\n"
      "Example: sfrida markers --out sheet.png --dpi 300 --pdf sheet.pdf");
  mc->add_option("--out", m->out, "PNG file to write")->required();
  mc->add_option("--pdf", m->pdf, "also write the sheet as a one-page PDF of the canvas's size (print at 100%)");
  mc->add_option("--dpi", m->dpi, "printer resolution, " + kDpi.help())->capture_default_str();
  mc->add_option("--models", m->models, "models folder with scene.json (the canvas size; default: found from the program)");
  mc->add_flag("--quiet", m->quiet, "no summary line");
  mc->callback([m] { run_markers(*m); });

  auto r = std::make_shared<RegisterCli>();
  auto* rc = app.add_subcommand(
      "register",
      "Registers a photo of a canvas with the printed markers onto the planner's raster (the canvas seen\n"
      "square-on, at --width pixels). Exit 2 when the markers are not found.\n"
      "Example: sfrida register --photo canvas.jpg --out registered.png");
  rc->add_option("--photo", r->photo, "photo of the canvas (PNG, JPEG, ...)")->required();
  rc->add_option("--out", r->out, "PNG file to write")->required();
  rc->add_option("--width", r->width, "raster width [px], " + kRasterWidth.help())->capture_default_str();
  rc->add_option("--models", r->models, "models folder with scene.json (the canvas size; default: found from the program)");
  rc->add_flag("--quiet", r->quiet, "no summary line");
  rc->callback([r] { run_register(*r); });
}

}  // namespace sfrida::app
