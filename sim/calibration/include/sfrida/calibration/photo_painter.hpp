#pragma once
/// A canvas painted outside the program, by a real robot or a person, seen
/// through the photos they took: calibration and batch painting run on it as
/// on the twin (docs/calibration.md#photos-of-a-real-canvas).
#include <span>
#include <string>

#include "sfrida/calibration/calibrate_painter.hpp"
#include "sfrida/capture/photo_folder.hpp"

namespace sfrida::sim {

/// paint() paints nothing here (the strokes were, or are being, painted
/// outside); photograph() is the folder's next photo: photo_00 of the blank
/// canvas, then one after each batch.
class PhotoPainter : public CanvasPainter {
 public:
  explicit PhotoPainter(PhotoFolder folder) : folder_(std::move(folder)) {}
  void paint(std::span<const planner::Stroke> /*strokes*/) override {}
  Image photograph() override { return folder_.next(); }
  std::string describe() const override { return "photos " + folder_.dir().string(); }
  PhotoFolder& folder() { return folder_; }

 private:
  PhotoFolder folder_;
};

}  // namespace sfrida::sim
