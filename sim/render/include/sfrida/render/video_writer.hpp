#pragma once
/// H.264 video through the ffmpeg program: raw RGB frames piped to
/// `ffmpeg -f rawvideo ... -c:v libx264 -pix_fmt yuv420p`, single-threaded and
/// bit-exact, written to a temporary file renamed on close().
#include <filesystem>
#include <sys/types.h>

#include "sfrida/render/offscreen_renderer.hpp"

namespace sfrida::sim {

class VideoWriter {
 public:
  /// Starts ffmpeg for `width` x `height` (both even) at `fps` frames/s.
  /// Throws RuntimeFailure when ffmpeg cannot be started.
  VideoWriter(const std::filesystem::path& path, int width, int height, double fps);
  ~VideoWriter();  ///< abandons an unclosed video (kills ffmpeg, removes the temporary file)
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Appends one frame (must have the writer's size).
  void write(const RgbFrame& frame);
  /// Finishes the file and renames it into place; throws RuntimeFailure when
  /// ffmpeg failed.
  void close();
  long frames() const { return frames_; }

 private:
  std::filesystem::path path_, temp_path_;
  int width_, height_;
  int pipe_fd_{-1};
  pid_t pid_{-1};
  long frames_{0};
};

}  // namespace sfrida::sim
