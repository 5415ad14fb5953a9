// A one-page PDF of one image (apps/capture/image_pdf.hpp).
#include "capture/image_pdf.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "sfrida/core/error.hpp"

namespace sfrida::app {
namespace {

std::string deflated_rgb(const Image& image) {
  std::vector<unsigned char> raw(image.size());
  for (std::size_t i = 0; i < raw.size(); ++i)
    raw[i] = static_cast<unsigned char>(std::lround(std::clamp(image.rgb[i], 0.0, 1.0) * 255.0));
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string out(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(out.data()), &size, raw.data(), static_cast<uLong>(raw.size()), 9) != Z_OK)
    throw std::runtime_error("image_pdf: zlib could not compress the image");
  out.resize(size);
  return out;
}

}  // namespace

std::string image_pdf(const Image& image, double width_pt, double height_pt) {
  // To 1/100 pt (3.5 µm): 0.254 m is 720 pt, not 720.0000000000001.
  const auto points = [](double pt) { return format_number(std::round(pt * 100.0) / 100.0); };
  const std::string w = points(width_pt), h = points(height_pt);
  const std::string pixels = deflated_rgb(image);
  const std::string content = "q " + w + " 0 0 " + h + " 0 0 cm /Im0 Do Q\n";
  const std::vector<std::string> objects = {
      "<< /Type /Catalog /Pages 2 0 R >>",
      "<< /Type /Pages /Kids [3 0 R] /Count 1 >>",
      "<< /Type /Page /Parent 2 0 R /MediaBox [0 0 " + w + " " + h +
          "] /Resources << /XObject << /Im0 4 0 R >> >> /Contents 5 0 R >>",
      "<< /Type /XObject /Subtype /Image /Width " + std::to_string(image.width) + " /Height " +
          std::to_string(image.height) + " /ColorSpace /DeviceRGB /BitsPerComponent 8 /Filter /FlateDecode /Length " +
          std::to_string(pixels.size()) + " >>\nstream\n" + pixels + "\nendstream",
      "<< /Length " + std::to_string(content.size()) + " >>\nstream\n" + content + "endstream"};
  // A binary comment on line 2 tells file transfer tools the file is binary (§7.5.2).
  std::string pdf = "%PDF-1.4\n%\xE2\xE3\xCF\xD3\n";
  std::vector<std::size_t> offsets;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    offsets.push_back(pdf.size());
    pdf += std::to_string(i + 1) + " 0 obj\n" + objects[i] + "\nendobj\n";
  }
  const std::size_t xref = pdf.size();
  pdf += "xref\n0 " + std::to_string(objects.size() + 1) + "\n0000000000 65535 f \n";
  char entry[24];
  for (const std::size_t at : offsets) {
    std::snprintf(entry, sizeof entry, "%010zu 00000 n \n", at);  // 20 bytes each (§7.5.4)
    pdf += entry;
  }
  pdf += "trailer\n<< /Size " + std::to_string(objects.size() + 1) + " /Root 1 0 R >>\nstartxref\n" +
         std::to_string(xref) + "\n%%EOF\n";
  return pdf;
}

}  // namespace sfrida::app
