#pragma once
/// H.264 video through the ffmpeg program: raw RGB frames piped to
/// `ffmpeg -f rawvideo ... -c:v libx264 -pix_fmt yuv420p`, single-threaded and
/// bit-exact, written to a temporary file renamed on close(). Frames are
/// handed to a writer thread through a queue of at most kMaxQueuedFrames, so
/// the simulation goes on while ffmpeg takes a frame (docs/performance.md).
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <string>
#include <sys/types.h>
#include <thread>
#include <vector>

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

  /// The most frames waiting for ffmpeg; write() blocks while the queue is full.
  static constexpr std::size_t kMaxQueuedFrames = 8;

  /// Appends one frame (must have the writer's size): queues a copy. Throws
  /// RuntimeFailure when ffmpeg stopped reading.
  void write(const RgbFrame& frame);
  /// Finishes the file and renames it into place; throws RuntimeFailure when
  /// ffmpeg failed.
  void close();
  long frames() const { return frames_; }

 private:
  std::filesystem::path path_, temp_path_;
  int width_, height_;
  void pipe_frames();  // the writer thread's loop
  void stop_writer(bool abandon);
  int pipe_fd_{-1};
  pid_t pid_{-1};
  long frames_{0};
  std::thread writer_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::vector<unsigned char>> queued_;
  std::vector<std::vector<unsigned char>> spare_;  // written frames' buffers, reused
  bool closing_{false};
  std::string failure_;  // set by the writer thread when ffmpeg stopped reading
};

}  // namespace sfrida::sim
