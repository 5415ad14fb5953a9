#pragma once
/// A one-page PDF holding one image at a given physical size (PDF 1.4,
/// ISO 32000-1 §7.5 file structure, §8.9 image XObjects): what a printer
/// needs to print the marker sheet at true size without the PNG's pHYs
/// chunk being honoured. The image is 8-bit DeviceRGB, Flate-compressed
/// (zlib, level 9); the output is byte-identical for the same image.
#include <string>

#include "sfrida/core/image.hpp"

namespace sfrida::app {

/// The PDF file's bytes: one page of width_pt x height_pt points (1/72 inch)
/// filled by `image`.
std::string image_pdf(const Image& image, double width_pt, double height_pt);

}  // namespace sfrida::app
