// The cost of one planner iteration with a TorchScript image encoder of
// ViT-B/32's size and shape (random seeded weights, made at run time by
// make_vit_b32.py with Debian's python3-torch), plain and with 1 and 10
// augmented views, beside the analytic encoder's (docs/plugins.md#speed).
// One iteration = render forward, objective, render backward, as in
// guidance_bench: 100 strokes on the default 256 x 205 raster, renderer on
// one thread, a new painting every iteration; the model sees 224 x 224.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "sfrida/guidance/guidance_terms.hpp"
#include "sfrida/guidance/sound_encoder.hpp"
#include "sfrida/objective/image_losses.hpp"
#include "sfrida/stroke/render.hpp"
#include "bench_strokes.hpp"
#include "sfrida/torch_guidance/torch_models.hpp"

namespace sfrida {
namespace {

// Where make_vit_b32.py writes the model (~350 MB, kept between runs).
std::filesystem::path vit_model() { return std::filesystem::path(SFRIDA_BENCH_MODELS) / "vit_b32.pt"; }

// Random strokes on the default raster: a plan's state mid-optimization.
struct IterationSetup {
  CanvasRaster raster = CanvasRaster::with_width(CanvasSize{}, 256);
  std::vector<planner::Stroke> strokes = test::random_bench_strokes(raster, 100);
  Image background{raster.width_px, raster.height_px, Rgb{1.0, 1.0, 1.0}};
};

std::vector<double> random_target(std::size_t dim) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> t(dim);
  for (double& x : t) x = n(rng);
  return t;
}

void run_iterations(benchmark::State& state, const planner::Objective& objective) {
  const IterationSetup s;
  planner::RenderOptions ro;
  ro.threads = 1;
  planner::StrokeRenderer renderer(s.raster, planner::BrushModel{}, ro);
  std::vector<double> grad_image(3 * static_cast<std::size_t>(s.raster.width_px) * s.raster.height_px);
  std::vector<planner::StrokeGradient> grad_strokes(s.strokes.size());
  std::vector<planner::Stroke> strokes = s.strokes;
  planner::ObjectiveWorkspace workspace = objective.make_workspace();
  int k = 0;
  for (auto _ : state) {
    strokes[0].color.r = 0.3 + 0.001 * (++k % 100);  // a new painting (and new views) every iteration
    const Image& painted = renderer.forward(strokes, s.background);
    benchmark::DoNotOptimize(objective.evaluate(painted, strokes, grad_image, grad_strokes, workspace));
    benchmark::DoNotOptimize(renderer.backward(grad_image));
  }
}

// The renderer alone (an L2 term against white): what every iteration pays.
void BM_IterationRenderOnly(benchmark::State& state) {
  const IterationSetup s;
  planner::Objective o;
  o.add(std::make_shared<planner::TargetL2Term>(s.background), 1.0);
  run_iterations(state, o);
}
BENCHMARK(BM_IterationRenderOnly)->Unit(benchmark::kMillisecond);

// The analytic encoder: the sound term against an audio embedding (7 axes).
void BM_IterationAnalyticSound(benchmark::State& state) {
  planner::Objective o;
  o.add(std::make_shared<planner::SoundTerm>(random_target(planner::kSharedAxes),
                                             std::make_shared<planner::CrossModalImageEncoder>()),
        1.0);
  run_iterations(state, o);
}
BENCHMARK(BM_IterationAnalyticSound)->Unit(benchmark::kMillisecond);

// The ViT-B/32-sized plug-in: 1 - cos(E(painting), text embedding), --augs N.
void BM_IterationVitB32(benchmark::State& state) {
  const planner::ImageAugmentation augmentation{.views = static_cast<int>(state.range(0)), .seed = 3};
  const auto encoder = std::make_shared<planner::TorchImageEncoder>(vit_model(), augmentation);
  planner::Objective o;
  o.add(std::make_shared<planner::EmbeddingTerm>("text_embedding", random_target(512), encoder), 1.0);
  run_iterations(state, o);
  state.counters["views"] = encoder->loss_views();
}
BENCHMARK(BM_IterationVitB32)->ArgName("augs")->Arg(0)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);

// The model's forward pass alone on the painting (what encode() costs, e.g.
// for a report), for the forward/backward split.
void BM_VitB32Forward(benchmark::State& state) {
  const IterationSetup s;
  const planner::TorchImageEncoder encoder(vit_model());
  Image painted = planner::StrokeRenderer(s.raster, planner::BrushModel{}).render(s.strokes, s.background);
  int k = 0;
  for (auto _ : state) {
    painted.rgb[0] = 0.3 + 0.001 * (++k % 100);
    benchmark::DoNotOptimize(encoder.encode(painted));
  }
}
BENCHMARK(BM_VitB32Forward)->Unit(benchmark::kMillisecond);

// Makes the model on the first run (make_vit_b32.py, seeded: the same
// weights every time).
bool ensure_vit_model() {
  if (std::filesystem::exists(vit_model()) && std::filesystem::exists(std::filesystem::path(vit_model()).replace_extension(".json")))
    return true;
  const std::string command = std::string("'") + SFRIDA_SYSTEM_PYTHON + "' '" + SFRIDA_BENCH_SCRIPT + "' '" +
                              SFRIDA_BENCH_MODELS + "'";
  std::fprintf(stderr, "torch_bench: making the ViT-B/32-sized model: %s\n", command.c_str());
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "torch_bench: %s failed\n", command.c_str());
    return false;
  }
  return true;
}

}  // namespace
}  // namespace sfrida

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (!sfrida::ensure_vit_model()) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
