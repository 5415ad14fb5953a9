#include "video_pipeline.hpp"

#include <memory>

#include "sfrida/core/error.hpp"

namespace sfrida::sim {
namespace {
// As OffscreenRenderer's own scene.
constexpr int kMaxGeoms = 4000;
}  // namespace

VideoPipeline::VideoPipeline(const mjModel* m, const VideoLayout& layout, Sink sink)
    : layout_(layout), sink_(std::move(sink)), model_(m) {
  for (VideoFrameJob& job : jobs_) {
    mjv_defaultScene(&job.overview);
    mjv_makeScene(m, &job.overview, kMaxGeoms);
    mjv_defaultScene(&job.inset);
    mjv_makeScene(m, &job.inset, kMaxGeoms);
  }
  thread_ = std::thread([this] { draw_frames(); });
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return ready_ || failure_ != nullptr; });
  if (failure_ != nullptr) {
    lock.unlock();
    thread_.join();
    for (VideoFrameJob& job : jobs_) {
      mjv_freeScene(&job.overview);
      mjv_freeScene(&job.inset);
    }
    std::rethrow_exception(failure_);
  }
}

VideoPipeline::~VideoPipeline() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
  for (VideoFrameJob& job : jobs_) {
    mjv_freeScene(&job.overview);
    mjv_freeScene(&job.inset);
  }
}

void VideoPipeline::draw_frames() {
  // The context lives and dies on this thread: OSMesa binds a context to the
  // thread that makes it current.
  std::unique_ptr<OffscreenRenderer> renderer;
  try {
    renderer = std::make_unique<OffscreenRenderer>(model_);
  } catch (...) {
    std::lock_guard lock(mutex_);
    failure_ = std::current_exception();
    changed_.notify_all();
    return;
  }
  std::unique_lock lock(mutex_);
  ready_ = true;
  changed_.notify_all();
  for (;;) {
    changed_.wait(lock, [&] { return stopping_ || drawn_ < submitted_; });
    if (stopping_) return;
    VideoFrameJob& job = jobs_[drawn_ % 2];
    lock.unlock();
    std::exception_ptr failed;
    try {
      draw(job, *renderer);
    } catch (...) {
      failed = std::current_exception();
    }
    lock.lock();
    times_ = renderer->times();
    if (failed != nullptr) {
      failure_ = failed;
      changed_.notify_all();
      return;
    }
    ++drawn_;
    changed_.notify_all();
  }
}

void VideoPipeline::draw(VideoFrameJob& job, OffscreenRenderer& renderer) {
  const TexelRect& t = job.texels;
  if (!t.empty()) renderer.upload_texels(layout_.paint_texture, t.u0, t.v0, t.u1, t.v1, job.texel_rgb.data(), t.u1 - t.u0);
  renderer.draw(job.overview, frame_, layout_.width, layout_.height);
  if (layout_.inset.width > 0) {
    renderer.draw(job.inset, inset_, layout_.inset.width, layout_.inset.height);
    draw_inset(frame_, inset_, layout_.inset);
  }
  if (!job.caption.empty()) draw_caption(frame_, job.caption);
  sink_(frame_);
}

VideoFrameJob& VideoPipeline::next_job() {
  std::unique_lock lock(mutex_);
  // Both jobs are taken while one is drawn and the other waits for it.
  changed_.wait(lock, [&] { return failure_ != nullptr || submitted_ - drawn_ < 2; });
  if (failure_ != nullptr) std::rethrow_exception(failure_);
  return jobs_[submitted_ % 2];
}

void VideoPipeline::submit() {
  {
    std::lock_guard lock(mutex_);
    ++submitted_;
  }
  changed_.notify_all();
}

void VideoPipeline::drain() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return failure_ != nullptr || drawn_ == submitted_; });
  if (failure_ != nullptr) std::rethrow_exception(failure_);
}

RenderTimes VideoPipeline::times() const {
  std::lock_guard lock(mutex_);
  return times_;
}

}  // namespace sfrida::sim
