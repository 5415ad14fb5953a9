// Guidance speed: audio feature extraction (as a multiple of real time) and
// one planner iteration (render, objective, backward) with every guidance
// term against an image-only objective.
#include <benchmark/benchmark.h>

#include "sfrida/guidance/audio_clip.hpp"
#include "sfrida/guidance/audio_features.hpp"
#include "sfrida/guidance/emotion_model.hpp"
#include "sfrida/guidance/guidance_terms.hpp"
#include "sfrida/objective/image_losses.hpp"
#include "sfrida/stroke/render.hpp"
#include "bench_strokes.hpp"
#include "paired_timing.hpp"
#include "sfrida/guidance/sketch_term.hpp"
#include "sfrida/guidance/sound_encoder.hpp"
#include "sfrida/guidance/style_term.hpp"

namespace sfrida {
namespace {

std::filesystem::path asset(const std::string& rel) { return std::filesystem::path(SFRIDA_SOURCE_DIR) / "assets" / rel; }

void BM_AudioFeatures(benchmark::State& state) {
  const planner::AudioClip clip = planner::read_audio(asset("sounds/thunder.wav"));
  for (auto _ : state) benchmark::DoNotOptimize(planner::extract_audio_features(clip));
  // Seconds of audio per second of wall time = multiple of real time.
  state.counters["x_realtime"] =
      benchmark::Counter(clip.duration_s() * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_AudioFeatures)->Unit(benchmark::kMillisecond);

// A plan's state mid-optimization: random strokes on the default 256-px
// raster; the argument is the stroke count (100, and sfrida plan's default 400).
struct IterationSetup {
  CanvasRaster raster = CanvasRaster::with_width(CanvasSize{}, 256);
  std::vector<planner::Stroke> strokes;
  Image background{raster.width_px, raster.height_px};
  Image target{raster.width_px, raster.height_px};
  explicit IterationSetup(int count = 100) {
    strokes = test::random_bench_strokes(raster, count);
    for (int v = 0; v < target.height; ++v)
      for (int x = 0; x < target.width; ++x) target.at(x, v, 0) = static_cast<double>(v) / target.height;
  }
};

// sfrida plan --target: L2 (weight 1) and the multi-scale structure term.
void add_image_terms(planner::Objective& o, const IterationSetup& s) {
  o.add(std::make_shared<planner::TargetL2Term>(s.target), 1.0);
  o.add(std::make_shared<planner::TargetStructureTerm>(s.target), 0.05);
}

void add_guidance_terms(planner::Objective& o, const IterationSetup& s) {
  const auto emotion = std::make_shared<planner::ColorEmotionModel>();
  const auto f_a = planner::CrossModalAudioEncoder().encode(planner::read_audio(asset("sounds/thunder.wav")));
  o.add(std::make_shared<planner::SoundTerm>(f_a, std::make_shared<planner::CrossModalImageEncoder>()), 1.0);
  planner::EmotionVector tone{};
  tone[7] = 1.0;
  o.add(std::make_shared<planner::SpeechTerm>("paint a blue sea under a red sky", tone, emotion), 1.0);
  o.add(std::make_shared<planner::EmotionTerm>(planner::parse_emotion_name("awe"), emotion), 1.0);
  o.add(std::make_shared<planner::TextTerm>(planner::interpret_text("a green tree on a yellow field"), emotion), 1.0);
  o.add(std::make_shared<planner::SketchTerm>(s.target), 20.0);
  o.add(std::make_shared<planner::StyleTerm>(s.target), 1.0);
}

// What one planner iteration needs besides the objective: the renderer (one
// thread: the same work in every variant, independent of the machine's
// load), the gradient buffers and the strokes, of which the first changes
// color every iteration so that each is a new painting, as in the optimizer.
struct IterationRig {
  const IterationSetup& s;
  planner::StrokeRenderer renderer{s.raster, planner::BrushModel{}, planner::RenderOptions{.threads = 1}};
  std::vector<double> grad_image = std::vector<double>(3 * static_cast<std::size_t>(s.raster.width_px) * s.raster.height_px);
  std::vector<planner::StrokeGradient> grad_strokes = std::vector<planner::StrokeGradient>(s.strokes.size());
  std::vector<planner::Stroke> strokes = s.strokes;
  int k = 0;

  void next_painting() { strokes[0].color.r = 0.3 + 0.001 * (++k % 100); }
  // Render, evaluate, backward; the workspace is kept, as the optimizer keeps it.
  void iterate(const planner::Objective& objective, planner::ObjectiveWorkspace& workspace) {
    const Image& painted = renderer.forward(strokes, s.background);
    benchmark::DoNotOptimize(objective.evaluate(painted, strokes, grad_image, grad_strokes, workspace));
    benchmark::DoNotOptimize(renderer.backward(grad_image));
  }
};

void run_iterations(benchmark::State& state, const planner::Objective& objective, const IterationSetup& s) {
  IterationRig rig{s};
  planner::ObjectiveWorkspace workspace = objective.make_workspace();
  for (auto _ : state) {
    rig.next_painting();
    rig.iterate(objective, workspace);
  }
}

void BM_PlannerIterationImageOnly(benchmark::State& state) {
  const IterationSetup s(static_cast<int>(state.range(0)));
  planner::Objective o;
  add_image_terms(o, s);
  run_iterations(state, o, s);
}
BENCHMARK(BM_PlannerIterationImageOnly)->Arg(100)->Arg(400)->Unit(benchmark::kMillisecond);

void BM_PlannerIterationAllGuidance(benchmark::State& state) {
  const IterationSetup s(static_cast<int>(state.range(0)));
  planner::Objective o;
  add_image_terms(o, s);
  add_guidance_terms(o, s);
  run_iterations(state, o, s);
}
BENCHMARK(BM_PlannerIterationAllGuidance)->Arg(100)->Arg(400)->Unit(benchmark::kMillisecond);

// The ratio of the two iterations above, measured in pairs: each timing
// loop runs one image-only and one all-guidance iteration on the same
// strokes, in alternating order, and times each on the thread's CPU clock
// (everything runs on this thread: the renderer with one thread, the
// objective serial). Run one after the other, the two benchmarks above see
// the machine at different speeds (it drifts by up to 1.6x within minutes);
// paired, the drift falls on both alike. `ratio` is all-guidance CPU time
// over image-only CPU time, summed over the pairs.
void BM_GuidanceOverheadPaired(benchmark::State& state) {
  const IterationSetup s(static_cast<int>(state.range(0)));
  planner::Objective image_only, all_guidance;
  add_image_terms(image_only, s);
  add_image_terms(all_guidance, s);
  add_guidance_terms(all_guidance, s);
  IterationRig rig{s};
  planner::ObjectiveWorkspace ws_image = image_only.make_workspace(), ws_all = all_guidance.make_workspace();
  test::time_in_pairs(
      state, "image_only", "all_guidance", [&] { rig.next_painting(); },  // a new painting each pair
      [&] { rig.iterate(image_only, ws_image); }, [&] { rig.iterate(all_guidance, ws_all); });
}
BENCHMARK(BM_GuidanceOverheadPaired)->Arg(100)->Arg(400)->Unit(benchmark::kMillisecond);

// The guidance terms alone, without rendering, to see where the time goes.
void BM_GuidanceTermsOnly(benchmark::State& state) {
  const IterationSetup s;
  planner::Objective o;
  add_guidance_terms(o, s);
  Image img = planner::StrokeRenderer(s.raster, planner::BrushModel{}).render(s.strokes, s.background);
  std::vector<double> grad_image(img.size());
  std::vector<planner::StrokeGradient> grad_strokes(s.strokes.size());
  planner::ObjectiveWorkspace workspace = o.make_workspace();
  int k = 0;
  for (auto _ : state) {
    img.rgb[0] = 0.3 + 0.001 * (++k % 100);  // a new painting each time
    benchmark::DoNotOptimize(o.evaluate(img, s.strokes, grad_image, grad_strokes, workspace));
  }
}
BENCHMARK(BM_GuidanceTermsOnly)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sfrida
