#pragma once
/// Photos of a canvas taken outside the program (a person with a camera, a
/// real robot's camera), read from a folder in the order they were taken:
/// photo_00.png of the blank canvas, photo_01.png after the first batch, ...
/// A reader may wait for a photo that is not there yet, polling the folder
/// (docs/calibration.md#photos-of-a-real-canvas).
#include <chrono>
#include <filesystem>
#include <functional>
#include <string>

#include "sfrida/core/image.hpp"

namespace sfrida::sim {

/// How a PhotoFolder waits for a photo that is not there yet.
struct PhotoWait {
  /// Longest wait for one photo [s]; 0: a missing photo is an InputError at once.
  double timeout_s{0.0};
  double poll_s{0.5};  ///< between two looks at the folder [s] (> 0)
  /// Called once before waiting for photo k, with the path it waits for
  /// (e.g. to prompt a person).
  std::function<void(int k, const std::filesystem::path&)> on_wait{};
  /// Called at every poll; may throw to stop the wait (e.g. on SIGINT).
  std::function<void()> on_poll{};
  /// Appended to the message of a missing photo k (how to go on).
  std::function<std::string(int k)> missing_hint{};
};

/// The file name of photo k: "photo_KK.png", at least two digits.
std::string photo_name(int k);

class PhotoFolder {
 public:
  explicit PhotoFolder(std::filesystem::path dir, PhotoWait wait = {});
  /// Where photo k is: DIR/photo_KK.png, or .jpg / .jpeg when that exists
  /// and the .png does not (the .png path when none exists).
  std::filesystem::path path_of(int k) const;
  /// True when photo k is in the folder (any accepted extension).
  bool has(int k) const;
  /// Reads the next photo (0, then 1, ...). A photo that is not there is
  /// waited for as `wait` says; throws InputError naming the file when it is
  /// still missing (or unreadable) then.
  Image next();
  int taken() const { return next_; }  ///< photos read so far
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  PhotoWait wait_;
  int next_{0};
  Image wait_for(int k);
  std::string hint(int k) const;
};

}  // namespace sfrida::sim
