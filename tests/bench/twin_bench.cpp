// Physics real-time factor of the full twin scene (xArm7 + compliant brush +
// paint deposition), on one core: sim seconds per wall second, as a counter.
//  BM_TwinPressingStroke: only the stroke segment (brush pressed on the canvas).
//  BM_TwinOneStrokeRoutine: the whole routine of a one-stroke plan (travel, dip, stroke, cleaning, home).
//  BM_TwinCheckpointSave / BM_TwinCheckpointLoad: writing and restoring a checkpoint
//  after that routine (docs/reliability.md#checkpoint-size).
// Video frames per second (docs/twin.md#video), rendered, captioned and encoded
// as `sfrida execute` writes them, the arm mid-stroke:
//  BM_VideoFrame/...:0 (legacy): the frame before #16: 640 x 480, 4x anti-aliased, black
//    backdrop, no inset, no caption.
//  BM_VideoFrame/...:1 (default): 1280 x 720, no anti-aliasing, backdrop, top-view inset, caption.
//  BM_VideoFrame/...:2: the default frame 4x anti-aliased (what the video context leaves out).
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <unistd.h>

#include "sfrida/render/mujoco_runtime.hpp"
#include "sfrida/render/video_overlay.hpp"
#include "sfrida/render/video_writer.hpp"
#include "sfrida/motion/painting_routine.hpp"
#include "sfrida/twin/twin.hpp"
#include "sfrida/motion/twin_trajectory.hpp"

namespace sfrida::sim {
namespace {

planner::Plan one_stroke_plan() {
  planner::Plan p;
  p.strokes.push_back(planner::Stroke{.x = 0.12, .y = 0.10, .angle = 0.3, .length = 0.05, .z = 0.5, .color = {0.1, 0.2, 0.7}});
  p.palette = {p.strokes[0].color};
  return p;
}

struct Setup {
  planner::Plan plan = one_stroke_plan();
  TwinConfig config = make_twin_config(SFRIDA_SOURCE_DIR "/models", "xarm7", {}, plan.brush, plan_well_colors(plan, 12));
  TwinTrajectory traj;
};

TwinTrajectory routine_for(const TwinConfig& c, const planner::Plan& plan) {
  JointVector home(c.robot.dof());
  for (int j = 0; j < c.robot.dof(); ++j) home[j] = c.home[static_cast<std::size_t>(j)];
  return sample_for_twin(build_painting_routine(plan, c.robot, c.layout, c.brush, home).trajectory, kTwinSamplePeriod);
}

void run_segments(benchmark::State& state, bool stroke_only) {
  install_mujoco_handlers();
  Setup s;
  s.traj = routine_for(s.config, s.plan);
  std::size_t first = 0, last = s.traj.segments.size();
  if (stroke_only) {
    for (std::size_t i = 0; i < s.traj.segments.size(); ++i)
      if (s.traj.segments[i].kind == SegmentKind::stroke) first = i, last = i + 1;
  }
  const double sim_s = (s.traj.segments[last - 1].end - s.traj.segments[first].first) * s.traj.dt;
  double wall = 0.0;
  for (auto _ : state) {
    // Each repetition starts from the same state; building the twin and the
    // segments before the measured ones are outside the timing.
    state.PauseTiming();
    Twin fresh(s.config);
    if (first > 0) fresh.run(s.traj, 0, first, 0.0);
    state.ResumeTiming();
    const auto t1 = std::chrono::steady_clock::now();
    const auto r = fresh.run(s.traj, first, last, 0.0);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    if (r.status != TwinStatus::ok) state.SkipWithError(r.message.c_str());
  }
  state.counters["sim_s"] = sim_s;
  state.counters["real_time_factor"] = sim_s * static_cast<double>(state.iterations()) / wall;
}

void BM_TwinPressingStroke(benchmark::State& state) { run_segments(state, true); }
void BM_TwinOneStrokeRoutine(benchmark::State& state) { run_segments(state, false); }

// A twin that has painted one stroke, and its checkpoint on disk.
struct Checkpointed {
  Setup s;
  Twin twin{s.config};
  std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("sfrida_twin_bench_" + std::to_string(::getpid()) + ".bin");
  Checkpointed() {
    s.traj = routine_for(s.config, s.plan);
    twin.run(s.traj, 0, s.traj.segments.size(), 0.0);
    twin.save_checkpoint(file, "{}");
  }
  ~Checkpointed() { std::filesystem::remove(file); }
};

void BM_TwinCheckpointSave(benchmark::State& state) {
  install_mujoco_handlers();
  Checkpointed c;
  for (auto _ : state) c.twin.save_checkpoint(c.file, "{}");
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(c.file));
}

void BM_TwinCheckpointLoad(benchmark::State& state) {
  install_mujoco_handlers();
  Checkpointed c;
  for (auto _ : state) benchmark::DoNotOptimize(c.twin.load_checkpoint(c.file));
}
// Frames as the run writes them: rendered at the state reached mid-stroke,
// captioned (default), piped to ffmpeg; the time includes ffmpeg finishing.
void video_frames(benchmark::State& state, bool legacy, bool antialiased, bool fine) {
  install_mujoco_handlers();
  Setup s;
  if (antialiased) s.config.scene.video_multisamples = s.config.scene.multisamples;
  if (fine || legacy) {  // MuJoCo's default tessellation, as the photos are drawn
    s.config.scene.video_slices = 28;
    s.config.scene.video_stacks = 16;
  }
  if (legacy) {
    s.config.video_width = 640;
    s.config.video_height = 480;
    s.config.video_inset_width = 0;
    s.config.scene.backdrop = false;
    s.config.scene.video_multisamples = s.config.scene.multisamples;  // one context, 4x anti-aliased
  }
  s.traj = routine_for(s.config, s.plan);
  std::size_t stroke = 0;
  for (std::size_t i = 0; i < s.traj.segments.size(); ++i)
    if (s.traj.segments[i].kind == SegmentKind::stroke) stroke = i;
  Twin twin(s.config);
  twin.run(s.traj, 0, stroke + 1, 0.0);
  const std::filesystem::path video =
      std::filesystem::temp_directory_path() / ("sfrida_bench_video_" + std::to_string(::getpid()) + ".mp4");
  constexpr int kFrames = 60;
  long frames = 0;
  for (auto _ : state) {
    VideoWriter writer(video, s.config.video_width, s.config.video_height, 30.0);
    for (int i = 0; i < kFrames; ++i) {
      RgbFrame f = twin.render_overview();
      if (!legacy) draw_caption(f, {"strokes 1 / 1", "sim 12.3 s  (4x)"});
      writer.write(f);
    }
    writer.close();
    frames += kFrames;
  }
  std::filesystem::remove(video);
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}

void BM_VideoFrame(benchmark::State& state) {
  video_frames(state, state.range(0) == 0, state.range(0) == 2, state.range(0) == 3);
}

BENCHMARK(BM_TwinPressingStroke)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_TwinCheckpointSave)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwinCheckpointLoad)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwinOneStrokeRoutine)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_VideoFrame)->ArgName("legacy0_default1_aa2_fine3")->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

}  // namespace
}  // namespace sfrida::sim
