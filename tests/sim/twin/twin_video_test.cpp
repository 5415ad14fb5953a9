// The video thread's frames are the frames rendered in line: the same bytes,
// in order, at the same sim times (docs/performance.md#the-painting-run).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sfrida/render/video_overlay.hpp"
#include "twin_test_util.hpp"

namespace sfrida::sim::test {
namespace {

class TwinVideo : public TwinTest {};

TEST_F(TwinVideo, ThreadedFramesAreTheInLineFrames) {
  const planner::Plan plan = one_stroke_plan();
  constexpr double kPeriod = 0.25;  // sim seconds between frames
  const auto caption = [](double t) { return std::vector<std::string>{"sim " + std::to_string(t)}; };

  // The video thread's frames.
  Twin threaded(config_for(plan));
  const TwinTrajectory traj = routine_for(threaded, plan);
  std::vector<RgbFrame> frames;
  threaded.start_video([&](const RgbFrame& f) { frames.push_back(f); });
  TwinCallbacks cb;
  cb.video_period = kPeriod;
  cb.video_caption = [&] { return caption(threaded.stats().sim_time); };
  ASSERT_EQ(threaded.run(traj, 0, traj.segments.size(), 0.0, cb).status, TwinStatus::ok);
  threaded.finish_video();

  // In line: rendered in the sample callback, which comes at the same
  // multiples of the period (from the first one on; the video also has one at t = 0).
  Twin in_line(config_for(plan));
  std::vector<RgbFrame> expected;
  TwinCallbacks at;
  at.sample_period = kPeriod;
  at.sample_reads_paint = true;
  at.sample = [&](double t) {
    RgbFrame f = in_line.render_overview();
    draw_caption(f, caption(t));
    expected.push_back(f);
  };
  ASSERT_EQ(in_line.run(traj, 0, traj.segments.size(), 0.0, at).status, TwinStatus::ok);

  ASSERT_GT(expected.size(), 20U);
  ASSERT_EQ(frames.size(), expected.size() + 1);
  long differing_frames = 0;
  for (std::size_t k = 0; k < expected.size(); ++k) differing_frames += frames[k + 1].rgb != expected[k].rgb;
  EXPECT_EQ(differing_frames, 0);
  // The frames do change: the arm moves and the stroke appears.
  EXPECT_NE(frames.front().rgb, frames.back().rgb);
  // And the canvas is the same either way.
  EXPECT_EQ(threaded.canvas_image().rgb, in_line.canvas_image().rgb);
}

TEST_F(TwinVideo, AStoppedVideoDropsItsFramesAndCanStartAgain) {
  const planner::Plan plan = one_stroke_plan();
  Twin twin(config_for(plan));
  const TwinTrajectory traj = routine_for(twin, plan);
  long frames = 0;
  twin.start_video([&](const RgbFrame&) { ++frames; });
  TwinCallbacks cb;
  cb.video_period = 0.5;
  ASSERT_EQ(twin.run(traj, 0, 1, 0.0, cb).status, TwinStatus::ok);
  twin.stop_video();
  const long after_stop = frames;
  EXPECT_GT(after_stop, 0);
  // No video: no frames, and run() still works.
  ASSERT_EQ(twin.run(traj, 1, 2, 0.0, cb).status, TwinStatus::ok);
  EXPECT_EQ(frames, after_stop);
  twin.start_video([&](const RgbFrame&) { ++frames; });
  ASSERT_EQ(twin.run(traj, 2, traj.segments.size(), 0.0, cb).status, TwinStatus::ok);
  twin.finish_video();
  EXPECT_GT(frames, after_stop);
}

TEST_F(TwinVideo, ASinkThatThrowsStopsTheRunAtTheNextFrame) {
  const planner::Plan plan = one_stroke_plan();
  Twin twin(config_for(plan));
  const TwinTrajectory traj = routine_for(twin, plan);
  twin.start_video([](const RgbFrame&) { throw std::runtime_error("disk full"); });
  TwinCallbacks cb;
  cb.video_period = 0.1;
  EXPECT_THROW(
      {
        twin.run(traj, 0, traj.segments.size(), 0.0, cb);
        twin.finish_video();
      },
      std::runtime_error);
}

}  // namespace
}  // namespace sfrida::sim::test
