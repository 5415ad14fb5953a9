#pragma once
// The twin's video frames drawn on a thread of their own, while the physics
// goes on (docs/performance.md#the-painting-run). The simulation thread fills
// a frame's scenes (mjv_updateScene: CPU only) and the texels the paint
// changed since the last frame; the video thread uploads those texels, draws
// the overview and the inset through its own OSMesa context, adds the inset
// and the caption, and hands the frame to the sink. Two frames' scenes
// alternate, so one frame is filled while the other is drawn; the frames
// reach the sink in order, with the same bytes as rendering them in line.
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <mujoco/mujoco.h>

#include "sfrida/render/offscreen_renderer.hpp"
#include "sfrida/render/video_overlay.hpp"
#include "sfrida/twin/paint_buffer.hpp"

namespace sfrida::sim {

/// The video's frame layout.
struct VideoLayout {
  int width{}, height{};  ///< frame [px]
  int samples{};          ///< anti-aliasing of the video context
  FrameBox inset{};       ///< the top view's place (width 0: no inset)
  int paint_texture{-1};  ///< the paint texture's id in the model
};

/// One frame as the simulation thread fills it.
struct VideoFrameJob {
  mjvScene overview{}, inset{};
  TexelRect texels{};                    ///< the paint texels changed since the last frame
  std::vector<unsigned char> texel_rgb;  ///< their RGB, rows of texels.u1 - texels.u0
  std::vector<std::string> caption;
};

class VideoPipeline {
 public:
  using Sink = std::function<void(const RgbFrame& frame)>;
  /// Makes the video context on the new thread from `m` (whose <visual>
  /// must give the video's buffer size and anti-aliasing until the
  /// constructor returns) and the two frames' scenes.
  VideoPipeline(const mjModel* m, const VideoLayout& layout, Sink sink);
  ~VideoPipeline();  ///< abandons the frames not yet drawn
  VideoPipeline(const VideoPipeline&) = delete;
  VideoPipeline& operator=(const VideoPipeline&) = delete;

  /// The next frame to fill: waits until the thread is done drawing it.
  /// Rethrows what the thread or the sink threw.
  VideoFrameJob& next_job();
  /// Hands the job next_job() returned to the thread.
  void submit();
  /// Waits until every submitted frame reached the sink; rethrows what the
  /// thread or the sink threw.
  void drain();
  /// Where the video context's time went (read after drain()).
  RenderTimes times() const;

 private:
  void draw_frames();  // the thread's loop
  void draw(VideoFrameJob& job, OffscreenRenderer& renderer);
  VideoLayout layout_;
  Sink sink_;
  VideoFrameJob jobs_[2];
  long submitted_{0}, drawn_{0};  // counts of frames; job k is jobs_[k % 2]
  RgbFrame frame_, inset_;        // the thread's, reused
  bool stopping_{false}, ready_{false};
  std::exception_ptr failure_;
  RenderTimes times_{};
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::thread thread_;
  const mjModel* model_;  // read only while the constructor runs
};

}  // namespace sfrida::sim
