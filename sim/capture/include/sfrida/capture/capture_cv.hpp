#pragma once
// Private: conversions between planner images and OpenCV matrices.
#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "sfrida/core/image.hpp"

namespace sfrida::sim::detail {

/// RGB doubles (a copy).
inline cv::Mat to_mat64(const Image& img) {
  cv::Mat m(img.height, img.width, CV_64FC3);
  std::copy(img.rgb.begin(), img.rgb.end(), m.ptr<double>());
  return m;
}

inline Image from_mat64(const cv::Mat& m) {
  cv::Mat c = m.isContinuous() ? m : m.clone();
  Image img(c.cols, c.rows);
  std::copy(c.ptr<double>(), c.ptr<double>() + img.rgb.size(), img.rgb.begin());
  for (double& v : img.rgb) v = std::clamp(v, 0.0, 1.0);
  return img;
}

/// 8-bit luminance (Rec. 601 weights on the sRGB values), for detection.
inline cv::Mat to_gray8(const Image& img) {
  cv::Mat g(img.height, img.width, CV_8UC1);
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) {
      const double y = 0.299 * img.at(u, v, 0) + 0.587 * img.at(u, v, 1) + 0.114 * img.at(u, v, 2);
      g.at<unsigned char>(v, u) = static_cast<unsigned char>(std::lround(std::clamp(y, 0.0, 1.0) * 255.0));
    }
  return g;
}

}  // namespace sfrida::sim::detail
