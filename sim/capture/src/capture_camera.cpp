#include "sfrida/capture/capture_camera.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "sfrida/capture/capture_cv.hpp"

namespace sfrida::sim {

Eigen::Matrix3d photo_from_canvas(const PinholeCamera& cam) {
  // Optical axis z towards the target, image y down along canvas -y when unrolled.
  const Eigen::Vector3d z = (cam.target_C - cam.centre_C).normalized();
  const Eigen::Vector3d up{0, 1, 0};
  const Eigen::Vector3d y = -(up - up.dot(z) * z).normalized();
  const Eigen::Vector3d x = y.cross(z);
  const Eigen::Vector3d xr = std::cos(cam.roll) * x + std::sin(cam.roll) * y;
  const Eigen::Vector3d yr = -std::sin(cam.roll) * x + std::cos(cam.roll) * y;
  Eigen::Matrix3d R;
  R.row(0) = xr.transpose();
  R.row(1) = yr.transpose();
  R.row(2) = z.transpose();
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  K(0, 0) = K(1, 1) = cam.focal_px;
  K(0, 2) = cam.width / 2.0;
  K(1, 2) = cam.height / 2.0;
  Eigen::Matrix3d P;
  P.col(0) = R.col(0);
  P.col(1) = R.col(1);
  P.col(2) = -R * cam.centre_C;
  return K * P;
}

Image photograph_texture(const Image& texture, const CanvasRaster& tex, const PinholeCamera& cam, double noise,
                         std::uint64_t seed) {
  Eigen::Matrix3d C_from_tex = Eigen::Matrix3d::Zero();  // continuous texture pixels -> C
  C_from_tex(0, 0) = 1.0 / tex.scale();
  C_from_tex(1, 1) = -1.0 / tex.scale();
  C_from_tex(1, 2) = tex.canvas.height;
  C_from_tex(2, 2) = 1.0;
  Eigen::Matrix3d shift = Eigen::Matrix3d::Identity(), unshift = Eigen::Matrix3d::Identity(),
                  twice = Eigen::Matrix3d::Identity();
  shift(0, 2) = shift(1, 2) = 0.5;
  unshift(0, 2) = unshift(1, 2) = -0.5;
  twice(0, 0) = twice(1, 1) = 2.0;
  const Eigen::Matrix3d M = unshift * twice * photo_from_canvas(cam) * C_from_tex * shift;
  cv::Mat Mcv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Mcv.at<double>(r, c) = M(r, c);
  cv::Mat big, small;
  cv::warpPerspective(detail::to_mat64(texture), big, Mcv, cv::Size(2 * cam.width, 2 * cam.height), cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(0.25, 0.22, 0.2));
  cv::resize(big, small, cv::Size(cam.width, cam.height), 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(small, small, cv::Size(3, 3), 0.6);
  Image out = detail::from_mat64(small);
  if (noise > 0.0) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, noise);
    for (double& c : out.rgb) c = std::clamp(c + n(rng), 0.0, 1.0);
  }
  return out;
}

}  // namespace sfrida::sim
