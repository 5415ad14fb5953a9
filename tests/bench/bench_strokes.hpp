#pragma once
// The benchmarks' stroke set: `count` random strokes over the raster's
// canvas, seeded, the same for every benchmark that plans an iteration.
#include <random>
#include <vector>

#include "sfrida/core/canvas.hpp"
#include "sfrida/stroke/stroke.hpp"

namespace sfrida::test {

inline std::vector<planner::Stroke> random_bench_strokes(const CanvasRaster& raster, int count) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<planner::Stroke> strokes;
  for (int i = 0; i < count; ++i) {
    planner::Stroke s;
    s.x = u(rng) * raster.canvas.width;
    s.y = u(rng) * raster.canvas.height;
    s.angle = u(rng) * 6.28;
    s.length = 0.01 + 0.04 * u(rng);
    s.bend = 0.004 * (u(rng) - 0.5);
    s.z = 0.3 + 0.6 * u(rng);
    s.color = {u(rng), u(rng), u(rng)};
    strokes.push_back(s);
  }
  return strokes;
}

}  // namespace sfrida::test
