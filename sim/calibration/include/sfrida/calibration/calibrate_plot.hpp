#pragma once
// Private: small line and bar plots drawn with OpenCV (no Python at run time).
#include <string>

#include <opencv2/core.hpp>

#include "sfrida/core/image.hpp"

namespace sfrida::sim::detail {

Image from_bgr8(const cv::Mat& bgr);

/// A plot frame: data ranges mapped into a margin-inset rectangle of a 640x420 image.
struct Axes {
  cv::Mat img;
  double x0, x1, y0, y1;
  int left{70}, right{20}, top{40}, bottom{50};
  cv::Point at(double x, double y) const;
};

Axes make_axes(double x0, double x1, double y0, double y1, const std::string& title, const std::string& xlabel,
               const std::string& ylabel, int xticks, int yticks);

/// A legend entry in the top-right corner (a dot or a line sample).
void legend(Axes& a, int row, const cv::Scalar& color, const std::string& text, bool filled_dot);

}  // namespace sfrida::sim::detail
