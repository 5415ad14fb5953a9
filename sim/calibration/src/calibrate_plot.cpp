#include "sfrida/calibration/calibrate_plot.hpp"

#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace sfrida::sim::detail {

Image from_bgr8(const cv::Mat& bgr) {
  Image img(bgr.cols, bgr.rows);
  for (int v = 0; v < bgr.rows; ++v)
    for (int u = 0; u < bgr.cols; ++u) {
      const auto& p = bgr.at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c) img.at(u, v, c) = p[2 - c] / 255.0;
    }
  return img;
}

cv::Point Axes::at(double x, double y) const {
  const double w = img.cols - left - right, h = img.rows - top - bottom;
  return {static_cast<int>(std::lround(left + (x - x0) / (x1 - x0) * w)),
          static_cast<int>(std::lround(top + (1.0 - (y - y0) / (y1 - y0)) * h))};
}

Axes make_axes(double x0, double x1, double y0, double y1, const std::string& title, const std::string& xlabel,
               const std::string& ylabel, int xticks, int yticks) {
  Axes a{cv::Mat(420, 640, CV_8UC3, cv::Scalar(255, 255, 255)), x0, x1, y0, y1};
  const cv::Scalar ink(40, 40, 40), grid(225, 225, 225);
  for (int i = 0; i <= yticks; ++i) {
    const double y = y0 + (y1 - y0) * i / yticks;
    cv::line(a.img, a.at(x0, y), a.at(x1, y), grid, 1);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", y);
    cv::putText(a.img, buf, a.at(x0, y) + cv::Point(-60, 5), cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1, cv::LINE_AA);
  }
  for (int i = 0; i <= xticks; ++i) {
    const double x = x0 + (x1 - x0) * i / xticks;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", x);
    cv::putText(a.img, buf, a.at(x, y0) + cv::Point(-10, 18), cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1, cv::LINE_AA);
  }
  cv::rectangle(a.img, a.at(x0, y1), a.at(x1, y0), ink, 1);
  cv::putText(a.img, title, {a.left, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.55, ink, 1, cv::LINE_AA);
  cv::putText(a.img, xlabel, {a.img.cols / 2 - 60, a.img.rows - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1,
              cv::LINE_AA);
  cv::putText(a.img, ylabel, {5, a.top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  return a;
}

void legend(Axes& a, int row, const cv::Scalar& color, const std::string& text, bool filled_dot) {
  const cv::Point p{a.img.cols - a.right - 300, a.top + 18 + 18 * row};
  if (filled_dot) cv::circle(a.img, p, 4, color, cv::FILLED, cv::LINE_AA);
  else cv::line(a.img, p - cv::Point(8, 0), p + cv::Point(8, 0), color, 2, cv::LINE_AA);
  cv::putText(a.img, text, p + cv::Point(14, 5), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(40, 40, 40), 1,
              cv::LINE_AA);
}

}  // namespace sfrida::sim::detail
