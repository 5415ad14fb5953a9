// Speed of the differentiable stroke renderer and of the image losses at the
// planner's default size (256 px wide, 400 strokes, default brush).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "sfrida/objective/image_losses.hpp"
#include "sfrida/stroke/render.hpp"
#include "paired_timing.hpp"

namespace sfrida {
namespace {

/// Strokes as the optimizer sees them: anywhere on the canvas, 0.5-5 cm long,
/// any direction, bend and press depth within the valid ranges.
std::vector<planner::Stroke> realistic_strokes(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const CanvasSize canvas;
  std::vector<planner::Stroke> strokes(static_cast<std::size_t>(n));
  for (planner::Stroke& s : strokes) {
    s.x = canvas.width * U(rng);
    s.y = canvas.height * U(rng);
    s.angle = std::numbers::pi * (2.0 * U(rng) - 1.0);
    s.length = 0.005 + 0.045 * U(rng);
    s.bend = planner::max_bend_for_length(s.length) * (2.0 * U(rng) - 1.0);
    s.z = planner::StrokeLimits::min_z + (planner::StrokeLimits::max_z - planner::StrokeLimits::min_z) * U(rng);
    s.color = {U(rng), U(rng), U(rng)};
  }
  return strokes;
}

void BM_RenderForward400(benchmark::State& state) {
  const CanvasRaster raster = CanvasRaster::with_width(CanvasSize{}, 256);
  planner::StrokeRenderer renderer(raster, planner::BrushModel{}, planner::RenderOptions{.threads = static_cast<int>(state.range(0))});
  const auto strokes = realistic_strokes(400, 1);
  const Image background(raster.width_px, raster.height_px);
  (void)renderer.forward(strokes, background);  // warm the tape outside the timed loop
  for (auto _ : state) benchmark::DoNotOptimize(renderer.forward(strokes, background).rgb.data());
}
BENCHMARK(BM_RenderForward400)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void BM_RenderForwardBackward400(benchmark::State& state) {
  const CanvasRaster raster = CanvasRaster::with_width(CanvasSize{}, 256);
  planner::StrokeRenderer renderer(raster, planner::BrushModel{}, planner::RenderOptions{.threads = static_cast<int>(state.range(0))});
  const auto strokes = realistic_strokes(400, 1);
  const Image background(raster.width_px, raster.height_px);
  std::vector<double> dloss(background.rgb.size());
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (double& v : dloss) v = U(rng);
  (void)renderer.forward(strokes, background);
  (void)renderer.backward(dloss);
  for (auto _ : state) {
    benchmark::DoNotOptimize(renderer.forward(strokes, background).rgb.data());
    benchmark::DoNotOptimize(renderer.backward(dloss).data());
  }
}
BENCHMARK(BM_RenderForwardBackward400)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// The renderer's AVX2 forms (segment scan, per-pixel edge and load) against
// its scalar forms, which give the same bits: forward + backward of the same
// 400 strokes on one thread, the two renderers alternating in each timing
// loop (thread CPU time). `ratio` is vector / scalar.
void BM_RenderVectorVsScalar400(benchmark::State& state) {
  const CanvasRaster raster = CanvasRaster::with_width(CanvasSize{}, 256);
  planner::StrokeRenderer vec(raster, planner::BrushModel{}, planner::RenderOptions{.threads = 1, .simd = true});
  planner::StrokeRenderer sca(raster, planner::BrushModel{}, planner::RenderOptions{.threads = 1, .simd = false});
  const auto strokes = realistic_strokes(400, 1);
  const Image background(raster.width_px, raster.height_px);
  std::vector<double> dloss(background.rgb.size(), 1e-3);
  const auto pass = [&](planner::StrokeRenderer& r) {
    benchmark::DoNotOptimize(r.forward(strokes, background).rgb.data());
    benchmark::DoNotOptimize(r.backward(dloss).data());
  };
  test::time_in_pairs(
      state, "scalar", "vector", [] {}, [&] { pass(sca); }, [&] { pass(vec); });
}
BENCHMARK(BM_RenderVectorVsScalar400)->Unit(benchmark::kMillisecond);

void BM_TargetStructureTerm256(benchmark::State& state) {
  const CanvasRaster raster = CanvasRaster::with_width(CanvasSize{}, 256);
  const planner::StrokeRenderer renderer(raster, planner::BrushModel{});
  const Image background(raster.width_px, raster.height_px);
  const Image target = renderer.render(realistic_strokes(400, 3), background);
  const Image painting = renderer.render(realistic_strokes(400, 4), background);
  const planner::TargetStructureTerm term(target);
  std::vector<double> grad(painting.rgb.size());
  const auto workspace = term.make_workspace();  // kept between iterations, as the optimizer keeps it
  if (state.range(0) > 1) workspace->set_pool(std::make_shared<ThreadPool>(static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(term.image_loss(painting, 1.0, grad, workspace.get()));
}
BENCHMARK(BM_TargetStructureTerm256)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// How the cost of one planner iteration grows (docs/planner.md#how-the-cost-grows):
// args (strokes, raster width px). One thread, CPU time, so the figures do
// not depend on the machine's load. "render" is forward + backward; "iteration"
// adds sfrida plan --target's objective (L2 + 0.05 x multi-scale structure).
// Counter fp_px: the mean capsule area of a stroke [px^2] at that width
// (length x width + the end discs), so that cost / (strokes x fp_px) shows
// whether the renderer grows linearly in strokes x footprint area.
struct ScalingSetup {
  CanvasRaster raster;
  std::vector<planner::Stroke> strokes;
  Image background, target;
  std::vector<double> dloss;
  double footprint_px2{};
  ScalingSetup(int n, int width)
      : raster(CanvasRaster::with_width(CanvasSize{}, width)), strokes(realistic_strokes(n, 1)),
        background(raster.width_px, raster.height_px), target(raster.width_px, raster.height_px) {
    const planner::BrushModel model;
    const double s = raster.scale();
    for (const auto& st : strokes) {
      const double w = model.width_at(st.z) * s, l = st.length * s;
      footprint_px2 += l * w + std::numbers::pi * 0.25 * w * w;
    }
    footprint_px2 /= n;
    for (int v = 0; v < target.height; ++v)
      for (int u = 0; u < target.width; ++u) target.at(u, v, 0) = static_cast<double>(v) / target.height;
    dloss.resize(background.rgb.size());
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    for (double& v : dloss) v = U(rng);
  }
};

void BM_ScaleRender(benchmark::State& state) {
  const ScalingSetup s(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  planner::StrokeRenderer renderer(s.raster, planner::BrushModel{}, planner::RenderOptions{.threads = 1});
  for (auto _ : state) {
    benchmark::DoNotOptimize(renderer.forward(s.strokes, s.background).rgb.data());
    benchmark::DoNotOptimize(renderer.backward(s.dloss).data());
  }
  state.counters["fp_px"] = s.footprint_px2;
}

void BM_ScaleIteration(benchmark::State& state) {
  const ScalingSetup s(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  planner::StrokeRenderer renderer(s.raster, planner::BrushModel{}, planner::RenderOptions{.threads = 1});
  planner::Objective objective;
  objective.add(std::make_shared<planner::TargetL2Term>(s.target), 1.0);
  objective.add(std::make_shared<planner::TargetStructureTerm>(s.target), 0.05);
  planner::ObjectiveWorkspace workspace = objective.make_workspace(1);
  std::vector<double> grad_image(s.background.rgb.size());
  std::vector<planner::StrokeGradient> grad_strokes(s.strokes.size());
  for (auto _ : state) {
    const Image& painted = renderer.forward(s.strokes, s.background);
    benchmark::DoNotOptimize(objective.evaluate(painted, s.strokes, grad_image, grad_strokes, workspace));
    benchmark::DoNotOptimize(renderer.backward(grad_image).data());
  }
  state.counters["fp_px"] = s.footprint_px2;
}

void scaling_args(benchmark::internal::Benchmark* b) {
  for (int n : {100, 400, 1600, 5000}) b->Args({n, 256});
  for (int w : {128, 512, 1024}) b->Args({400, w});
}
BENCHMARK(BM_ScaleRender)->Apply(scaling_args)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_ScaleIteration)->Apply(scaling_args)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace
}  // namespace sfrida
