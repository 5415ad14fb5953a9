#include "sfrida/render/video_overlay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace sfrida::sim {
namespace {

// The frame's bytes as an OpenCV image (no copy; RGB order, which drawing in
// grey and white does not care about).
cv::Mat as_mat(RgbFrame& frame) { return cv::Mat(frame.height, frame.width, CV_8UC3, frame.rgb.data()); }

}  // namespace

FrameBox top_right_inset(int frame_width, int frame_height, int width, double aspect) {
  const int margin = std::max(2, static_cast<int>(std::lround(0.02 * frame_height)));
  FrameBox box;
  box.width = width;
  box.height = static_cast<int>(std::lround(width / aspect));
  box.x = frame_width - margin - box.width;
  box.y = margin;
  return box;
}

void draw_inset(RgbFrame& frame, const RgbFrame& inset, const FrameBox& box) {
  constexpr int kBorder = 2;  // [px]
  if (inset.width != box.width || inset.height != box.height)
    throw std::invalid_argument("draw_inset: the inset is " + std::to_string(inset.width) + "x" +
                                std::to_string(inset.height) + ", its box " + std::to_string(box.width) + "x" +
                                std::to_string(box.height));
  if (box.x < kBorder || box.y < kBorder || box.x + box.width + kBorder > frame.width ||
      box.y + box.height + kBorder > frame.height)
    throw std::invalid_argument("draw_inset: the box does not fit in the frame");
  cv::Mat f = as_mat(frame);
  cv::rectangle(f, cv::Rect(box.x - kBorder, box.y - kBorder, box.width + 2 * kBorder, box.height + 2 * kBorder),
                cv::Scalar(255, 255, 255), cv::FILLED);
  const cv::Mat src(inset.height, inset.width, CV_8UC3, const_cast<unsigned char*>(inset.rgb.data()));
  src.copyTo(f(cv::Rect(box.x, box.y, box.width, box.height)));
}

void draw_caption(RgbFrame& frame, const std::vector<std::string>& lines) {
  if (lines.empty()) return;
  cv::Mat f = as_mat(frame);
  const double scale = frame.height / 720.0 * 0.8;
  const int thickness = std::max(1, static_cast<int>(std::lround(2 * frame.height / 720.0)));
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  int baseline = 0, width = 0;
  const int line_height = static_cast<int>(std::lround(frame.height * 0.048));
  for (const auto& l : lines) width = std::max(width, cv::getTextSize(l, font, scale, thickness, &baseline).width);
  const int pad = line_height / 3;
  const cv::Rect band(0, 0, std::min(frame.width, width + 3 * pad),
                      std::min(frame.height, static_cast<int>(lines.size()) * line_height + 2 * pad));
  // Darken the band to 40 %: legible on the light backdrop and on the table.
  cv::Mat roi = f(band);
  roi.convertTo(roi, -1, 0.4, 0.0);
  for (std::size_t i = 0; i < lines.size(); ++i)
    cv::putText(f, lines[i], cv::Point(pad + pad / 2, pad + static_cast<int>(i + 1) * line_height - line_height / 4),
                font, scale, cv::Scalar(255, 255, 255), thickness, cv::LINE_AA);
}

}  // namespace sfrida::sim
