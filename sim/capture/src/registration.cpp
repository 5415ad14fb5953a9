#include "sfrida/capture/registration.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <Eigen/Dense>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "sfrida/capture/capture_cv.hpp"
#include "sfrida/core/error.hpp"

namespace sfrida::sim {
namespace {

Eigen::Vector2d apply(const Eigen::Matrix3d& H, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = H * Eigen::Vector3d(p.x(), p.y(), 1.0);
  return {q.x() / q.z(), q.y() / q.z()};
}

std::string list_ids(const std::vector<int>& ids) {
  std::string s;
  for (int id : ids) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s.empty() ? "none" : s;
}

}  // namespace

Eigen::Vector2d Registration::to_canvas(const Eigen::Vector2d& uv_photo) const { return apply(H_C_photo, uv_photo); }

namespace {

// The layout's markers found in a photo: their ids and corner correspondences.
struct DetectedMarkers {
  std::vector<int> layout_ids;        // ascending
  std::vector<int> all_ids;           // every id detected, for messages
  std::vector<cv::Point2d> photo_px;  // continuous photo pixels
  std::vector<cv::Point2d> canvas_m;  // the same corners in C [m]
};

DetectedMarkers detect_markers(const Image& photo, const CanvasSize& canvas, const RegistrationOptions& options,
                               const std::string& what) {
  if (photo.width < 8 || photo.height < 8) throw InputError(what, "", "photo is empty or smaller than 8x8 pixels");
  if (options.min_markers < 2 || options.min_markers > 4)
    throw InputError(what, "min_markers", "must be in [2, 4] (got " + std::to_string(options.min_markers) + ")");
  const cv::Mat gray = detail::to_gray8(photo);
  const auto dict = cv::aruco::getPredefinedDictionary(options.markers.dictionary);
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  params->cornerRefinementWinSize = 3;
  std::vector<std::vector<cv::Point2f>> corners;
  DetectedMarkers found;
  cv::aruco::detectMarkers(gray, dict, corners, found.all_ids, params);
  // Only the layout's ids count; an id seen twice is ambiguous and dropped.
  std::map<int, int> seen;
  for (int id : found.all_ids) ++seen[id];
  for (const auto& g : canvas_marker_geometry(canvas, options.markers))
    for (std::size_t k = 0; k < found.all_ids.size(); ++k) {
      if (found.all_ids[k] != g.id || seen[g.id] != 1) continue;
      found.layout_ids.push_back(g.id);
      for (int c = 0; c < 4; ++c) {
        const auto ci = static_cast<std::size_t>(c);
        found.photo_px.emplace_back(corners[k][ci].x + 0.5, corners[k][ci].y + 0.5);
        found.canvas_m.emplace_back(g.corners_C[ci].x(), g.corners_C[ci].y());
      }
    }
  std::sort(found.layout_ids.begin(), found.layout_ids.end());
  return found;
}

Registration fit_registration(const DetectedMarkers& found, const RegistrationOptions& options, const std::string& what) {
  if (static_cast<int>(found.layout_ids.size()) < options.min_markers) {
    std::vector<int> expected(options.markers.ids.begin(), options.markers.ids.end());
    throw InputError(what, "", "found " + std::to_string(found.layout_ids.size()) +
                                   " of the 4 canvas markers (ArUco ids " + list_ids(expected) +
                                   "; detected: " + list_ids(found.all_ids) + "), at least " +
                                   std::to_string(options.min_markers) + " are needed to register the photo");
  }
  const cv::Mat H = cv::findHomography(found.photo_px, found.canvas_m, 0);
  if (H.empty()) throw InputError(what, "", "the canvas markers are degenerate: no homography");
  Registration reg;
  reg.marker_ids = found.layout_ids;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) reg.H_C_photo(r, c) = H.at<double>(r, c);
  double sum = 0.0;
  for (std::size_t i = 0; i < found.photo_px.size(); ++i)
    sum += (reg.to_canvas({found.photo_px[i].x, found.photo_px[i].y}) -
            Eigen::Vector2d(found.canvas_m[i].x, found.canvas_m[i].y))
               .squaredNorm();
  reg.rms_residual = std::sqrt(sum / static_cast<double>(found.photo_px.size()));
  return reg;
}

}  // namespace

Registration estimate_registration(const Image& photo, const CanvasSize& canvas, const RegistrationOptions& options,
                                   const std::string& what) {
  return fit_registration(detect_markers(photo, canvas, options, what), options, what);
}

std::optional<Registration> registration_if_marked(const Image& photo, const CanvasSize& canvas,
                                                   const RegistrationOptions& options, const std::string& what) {
  const DetectedMarkers found = detect_markers(photo, canvas, options, what);
  if (found.layout_ids.empty()) return std::nullopt;
  return fit_registration(found, options, what);
}

Image warp_to_raster(const Image& photo, const Registration& registration, const CanvasRaster& raster) {
  const Eigen::Matrix3d H_photo_C = registration.H_C_photo.inverse();
  // Supersampling factor: photo pixels per raster pixel, from the canvas's area in the photo.
  const CanvasSize& cs = raster.canvas;
  const std::array<Eigen::Vector2d, 4> corners{Eigen::Vector2d{0, 0}, Eigen::Vector2d{cs.width, 0},
                                               Eigen::Vector2d{cs.width, cs.height}, Eigen::Vector2d{0, cs.height}};
  double area2 = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = apply(H_photo_C, corners[i]), b = apply(H_photo_C, corners[(i + 1) % 4]);
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  const double ratio = std::sqrt(std::abs(area2) / 2.0 / (double(raster.width_px) * raster.height_px));
  const int k = std::clamp(static_cast<int>(std::ceil(ratio - 1e-9)), 1, 4);
  const CanvasRaster fine{cs, raster.width_px * k, raster.height_px * k};

  // OpenCV's pixel centres are integers; ours are at i + 0.5.
  Eigen::Matrix3d from_cv = Eigen::Matrix3d::Identity();
  from_cv(0, 2) = from_cv(1, 2) = 0.5;
  Eigen::Matrix3d to_cv = Eigen::Matrix3d::Identity();
  to_cv(0, 2) = to_cv(1, 2) = -0.5;
  Eigen::Matrix3d pixel_from_C = Eigen::Matrix3d::Zero();  // C [m] -> continuous fine-raster pixels
  pixel_from_C(0, 0) = fine.scale();
  pixel_from_C(1, 1) = -fine.scale();
  pixel_from_C(1, 2) = cs.height * fine.scale();
  pixel_from_C(2, 2) = 1.0;
  const Eigen::Matrix3d M = to_cv * pixel_from_C * registration.H_C_photo * from_cv;
  cv::Mat Mcv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Mcv.at<double>(r, c) = M(r, c);
  cv::Mat warped;
  cv::warpPerspective(detail::to_mat64(photo), warped, Mcv, cv::Size(fine.width_px, fine.height_px), cv::INTER_LINEAR,
                      cv::BORDER_REPLICATE);
  if (k > 1) {
    cv::Mat small;
    cv::resize(warped, small, cv::Size(raster.width_px, raster.height_px), 0, 0, cv::INTER_AREA);
    warped = small;
  }
  return detail::from_mat64(warped);
}

Image register_photo(const Image& photo, const CanvasRaster& raster, const RegistrationOptions& options,
                     const std::string& what) {
  return warp_to_raster(photo, estimate_registration(photo, raster.canvas, options, what), raster);
}

}  // namespace sfrida::sim
