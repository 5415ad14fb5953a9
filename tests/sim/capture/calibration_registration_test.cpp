// Registration of canvas photos: a canvas texture with the corner markers and
// a check pattern of dots is photographed by a synthetic pinhole camera
// (tilted, shifted, different focal lengths) and registered back.
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sfrida/core/error.hpp"
#include "sfrida/capture/markers.hpp"
#include "sfrida/capture/registration.hpp"

namespace sfrida::sim {
namespace {

struct Camera {
  Eigen::Vector3d centre_C;  // camera centre in C [m]
  Eigen::Vector3d target_C;  // the point it looks at [m]
  double roll{};             // about the optical axis [rad]
  double focal_px{};
  int width{800}, height{600};
};

/// H mapping points (x, y) of the canvas plane (z = 0) to continuous photo pixels.
Eigen::Matrix3d photo_from_canvas(const Camera& cam) {
  const Eigen::Vector3d z = (cam.target_C - cam.centre_C).normalized();
  const Eigen::Vector3d up{0, 1, 0};
  Eigen::Vector3d y = -(up - up.dot(z) * z).normalized();
  Eigen::Vector3d x = y.cross(z);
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

Eigen::Vector2d apply(const Eigen::Matrix3d& H, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = H * Eigen::Vector3d(p.x(), p.y(), 1.0);
  return {q.x() / q.z(), q.y() / q.z()};
}

const CanvasSize kCanvas{};

std::vector<Eigen::Vector2d> check_points() {
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 5; ++j) pts.emplace_back(0.04 + i * 0.029, 0.035 + j * 0.033);
  return pts;
}

/// A 4 px/mm texture: white, the markers, dark dots (radius 2 mm) at the check points.
Image make_texture(const CanvasRaster& tex, bool markers) {
  Image img(tex.width_px, tex.height_px, {0.95, 0.94, 0.90});
  const double r = 0.002;
  for (int v = 0; v < tex.height_px; ++v)
    for (int u = 0; u < tex.width_px; ++u) {
      const Eigen::Vector2d p = tex.to_canvas({u + 0.5, v + 0.5});
      for (const auto& c : check_points())
        if ((p - c).norm() < r)
          for (int ch = 0; ch < 3; ++ch) img.at(u, v, ch) = 0.1;
    }
  if (markers) draw_canvas_markers(img, tex);
  return img;
}

/// Photographs the texture: warp at twice the sensor resolution, area-average
/// (the sensor integrates), slight blur and seeded noise.
Image photograph(const Image& texture, const CanvasRaster& tex, const Camera& cam, std::uint64_t seed) {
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
  cv::Mat src(texture.height, texture.width, CV_64FC3);
  std::copy(texture.rgb.begin(), texture.rgb.end(), src.ptr<double>());
  cv::Mat big, small;
  cv::warpPerspective(src, big, Mcv, cv::Size(2 * cam.width, 2 * cam.height), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                      cv::Scalar(0.25, 0.22, 0.2));  // a dark table around the canvas
  cv::resize(big, small, cv::Size(cam.width, cam.height), 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(small, small, cv::Size(3, 3), 0.6);
  Image out(cam.width, cam.height);
  std::copy(small.ptr<double>(), small.ptr<double>() + out.rgb.size(), out.rgb.begin());
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (double& c : out.rgb) c = std::clamp(c + noise(rng), 0.0, 1.0);
  return out;
}

struct Errors {
  double homography_rms{};  // over marker corners and check points [m]
  double image_rms{};       // dot centroids in the registered raster image [m]
};

Errors registration_errors(const Camera& cam, int raster_width = 256) {
  const CanvasRaster tex = CanvasRaster::with_width(kCanvas, 1016);
  const Image photo = photograph(make_texture(tex, true), tex, cam, 7);
  const Registration reg = estimate_registration(photo, kCanvas);
  EXPECT_EQ(reg.marker_ids.size(), 4u);
  const Eigen::Matrix3d H = photo_from_canvas(cam);
  std::vector<Eigen::Vector2d> pts = check_points();
  for (const auto& g : canvas_marker_geometry(kCanvas))
    for (const auto& c : g.corners_C) pts.push_back(c);
  double sum = 0.0;
  for (const auto& p : pts) sum += (reg.to_canvas(apply(H, p)) - p).squaredNorm();
  Errors e;
  e.homography_rms = std::sqrt(sum / pts.size());

  // The registered image at the planner's resolution: darkness centroids of the dots.
  const CanvasRaster raster = CanvasRaster::with_width(kCanvas, raster_width);
  const Image reg_img = warp_to_raster(photo, reg, raster);
  double isum = 0.0;
  for (const auto& c : check_points()) {
    const Eigen::Vector2d px = raster.to_pixel(c);
    const int half = static_cast<int>(std::ceil(0.0045 * raster.scale()));
    double w = 0.0, su = 0.0, sv = 0.0;
    for (int v = static_cast<int>(px.y()) - half; v <= static_cast<int>(px.y()) + half; ++v)
      for (int u = static_cast<int>(px.x()) - half; u <= static_cast<int>(px.x()) + half; ++u) {
        const double dark = std::max(0.0, 0.9 - reg_img.at(u, v, 1));
        w += dark;
        su += dark * (u + 0.5);
        sv += dark * (v + 0.5);
      }
    EXPECT_GT(w, 0.0);
    isum += (raster.to_canvas({su / w, sv / w}) - c).squaredNorm();
  }
  e.image_rms = std::sqrt(isum / check_points().size());
  return e;
}

TEST(CalibrationRegistration, TiltedShiftedCameraWithinHalfMillimetre) {
  // 0.1 m off to the side and 0.06 m shifted: the optical axis is about 20 deg off the normal.
  const Camera cam{{0.227, 0.04, 0.33}, {0.13, 0.105, 0.0}, 0.05, 760.0};
  const Errors e = registration_errors(cam);
  std::printf("tilted+shifted: homography RMS %.3f mm, image RMS %.3f mm\n", e.homography_rms * 1e3, e.image_rms * 1e3);
  EXPECT_LE(e.homography_rms, 0.5e-3);
  EXPECT_LE(e.image_rms, 0.5e-3);
}

TEST(CalibrationRegistration, OtherFocalLengthRolledCamera) {
  // Longer lens from further away, rolled by 90 deg plus a little, tilted the other way.
  const Camera cam{{0.07, 0.15, 0.6}, {0.125, 0.1, 0.0}, 1.65, 1200.0, 640, 640};
  const Errors e = registration_errors(cam, 512);
  std::printf("rolled, f=1200: homography RMS %.3f mm, image RMS %.3f mm\n", e.homography_rms * 1e3,
              e.image_rms * 1e3);
  EXPECT_LE(e.homography_rms, 0.5e-3);
  EXPECT_LE(e.image_rms, 0.5e-3);
}

TEST(CalibrationRegistration, PhotoWithoutMarkersIsAClearError) {
  const CanvasRaster tex = CanvasRaster::with_width(kCanvas, 1016);
  const Camera cam{{0.127, 0.1, 0.35}, {0.127, 0.1, 0.0}, 0.0, 800.0};
  const Image photo = photograph(make_texture(tex, false), tex, cam, 3);
  try {
    (void)register_photo(photo, CanvasRaster::with_width(kCanvas, 256), {}, "top.png");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("top.png"), std::string::npos) << msg;
    EXPECT_NE(msg.find("found 0 of the 4 canvas markers"), std::string::npos) << msg;
  }
}

TEST(CalibrationRegistration, ThreeMarkersStillRegisterAndOneIsTooFew) {
  const CanvasRaster tex = CanvasRaster::with_width(kCanvas, 1016);
  Image texture = make_texture(tex, true);
  // Paint over the bottom-right marker (as a stroke might).
  const auto g = canvas_marker_geometry(kCanvas);
  auto cover = [&](const MarkerGeometry& m) {
    for (int v = 0; v < tex.height_px; ++v)
      for (int u = 0; u < tex.width_px; ++u) {
        const Eigen::Vector2d p = tex.to_canvas({u + 0.5, v + 0.5});
        if (p.x() > m.corners_C[3].x() - 1e-3 && p.x() < m.corners_C[1].x() + 1e-3 &&
            p.y() > m.corners_C[3].y() - 1e-3 && p.y() < m.corners_C[1].y() + 1e-3)
          for (int c = 0; c < 3; ++c) texture.at(u, v, c) = c == 0 ? 0.8 : 0.2;
      }
  };
  cover(g[2]);
  const Camera cam{{0.15, 0.08, 0.35}, {0.127, 0.1, 0.0}, 0.1, 800.0};
  const Registration reg = estimate_registration(photograph(texture, tex, cam, 5), kCanvas);
  EXPECT_EQ(reg.marker_ids, (std::vector<int>{0, 1, 3}));
  const Eigen::Matrix3d H = photo_from_canvas(cam);
  for (const auto& p : check_points()) EXPECT_LT((reg.to_canvas(apply(H, p)) - p).norm(), 0.75e-3);
  cover(g[0]);
  cover(g[1]);
  EXPECT_THROW((void)estimate_registration(photograph(texture, tex, cam, 5), kCanvas), InputError);
}

TEST(CalibrationRegistration, EightBitAndImageMarkersAgree) {
  const CanvasRaster r = CanvasRaster::with_width(kCanvas, 300);
  Image img(r.width_px, r.height_px);
  draw_canvas_markers(img, r);
  cv::Mat m(r.height_px, r.width_px, CV_8UC4, cv::Scalar(255, 255, 255, 7));
  draw_canvas_markers(m, r);
  int dark = 0;
  for (int v = 0; v < r.height_px; ++v)
    for (int u = 0; u < r.width_px; ++u) {
      const auto p = m.at<cv::Vec4b>(v, u);
      EXPECT_EQ(p[3], 7);
      EXPECT_NEAR(p[0] / 255.0, img.at(u, v, 0), 0.5 / 255.0 + 1e-12);
      if (p[0] < 128) ++dark;
    }
  EXPECT_GT(dark, 4 * 100);  // four markers of about 19x19 px, half of it black
  cv::Mat wrong(10, 10, CV_8UC3);
  EXPECT_THROW(draw_canvas_markers(wrong, r), InputError);
  EXPECT_TRUE(near_marker(kCanvas, {}, {0.005, 0.005}, 0.0));
  EXPECT_FALSE(near_marker(kCanvas, {}, {0.127, 0.1}, 0.01));
}

}  // namespace
}  // namespace sfrida::sim
