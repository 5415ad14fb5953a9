// Speed of the OTG on the distribution the random test checks
// (tests/sim/otg/otg_random_cases.hpp): one full solve per iteration, cycling
// through 4096 cases. The Baseline benchmarks run the frozen copy of the OTG
// before issue 15 (tests/bench/otg_baseline/) on the same cases, so the
// before/after ratio comes from one run on one machine (docs/trajectory.md#measured);
// BM_OtgPaired times the two in alternation, the ratio scripts/bench.sh reports.
#include <benchmark/benchmark.h>

#include <vector>

#include "otg_bench_cases.hpp"
#include "paired_timing.hpp"

namespace {

constexpr std::size_t kCases = 4096;

template <class Otg, class Trajectory, class Input>
void run(benchmark::State& state, std::size_t dofs, const std::vector<Input>& cases) {
  Otg otg(dofs);
  Trajectory trajectory;
  // Warm-up outside the timed loop: sizes every buffer once.
  for (const auto& c : cases) benchmark::DoNotOptimize(otg.calculate(c, trajectory));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(otg.calculate(cases[i], trajectory));
    benchmark::ClobberMemory();
    i = (i + 1) % cases.size();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Otg(benchmark::State& state) {
  const auto dofs = static_cast<std::size_t>(state.range(0));
  run<sfrida::sim::Otg, sfrida::sim::OtgTrajectory>(state, dofs, sfrida::sim::bench::otg_cases(dofs, kCases, 42 + dofs));
}
void BM_OtgBaseline(benchmark::State& state) {
  const auto dofs = static_cast<std::size_t>(state.range(0));
  run<otg_baseline::Otg, otg_baseline::OtgTrajectory>(
      state, dofs, sfrida::sim::bench::to_baseline(sfrida::sim::bench::otg_cases(dofs, kCases, 42 + dofs)));
}
// The two in one timing loop (tests/bench/paired_timing.hpp): each pair
// solves the same batch of cases with the frozen copy and with the current
// OTG, in alternating order, on the thread's CPU clock; `ratio` is current
// over frozen. Run apart, the two benchmarks above see the machine at
// different speeds (it drifts by up to 1.6x within minutes): their ratio
// moved between 0.53 and 0.73 in two runs of scripts/bench.sh.
void BM_OtgPaired(benchmark::State& state) {
  constexpr std::size_t kBatch = 256;  // solves per timed call, so the clock reads stay small beside them
  const auto dofs = static_cast<std::size_t>(state.range(0));
  const auto cases = sfrida::sim::bench::otg_cases(dofs, kCases, 42 + dofs);
  const auto old_cases = sfrida::sim::bench::to_baseline(cases);
  sfrida::sim::Otg otg(dofs);
  sfrida::sim::OtgTrajectory trajectory;
  otg_baseline::Otg old_otg(dofs);
  otg_baseline::OtgTrajectory old_trajectory;
  for (std::size_t i = 0; i < kCases; ++i) {  // warm-up: sizes every buffer once
    benchmark::DoNotOptimize(otg.calculate(cases[i], trajectory));
    benchmark::DoNotOptimize(old_otg.calculate(old_cases[i], old_trajectory));
  }
  std::size_t first = 0;
  const auto batch = [&](auto& solver, auto& traj, const auto& list) {
    for (std::size_t k = 0; k < kBatch; ++k) benchmark::DoNotOptimize(solver.calculate(list[first + k], traj));
    benchmark::ClobberMemory();
  };
  sfrida::test::time_in_pairs(
      state, "frozen", "current", [&] { first = (first + kBatch) % kCases; },
      [&] { batch(old_otg, old_trajectory, old_cases); }, [&] { batch(otg, trajectory, cases); });
  state.counters["solves_per_call"] = static_cast<double>(kBatch);
}

// Interleaved so that load changes on a shared machine hit both alike.
BENCHMARK(BM_OtgPaired)->Arg(7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OtgBaseline)->Arg(7);
BENCHMARK(BM_Otg)->Arg(7);
BENCHMARK(BM_OtgBaseline)->Arg(1);
BENCHMARK(BM_Otg)->Arg(1);

}  // namespace
