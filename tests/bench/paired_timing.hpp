#pragma once
// Two variants timed in alternation inside one timing loop, on the calling
// thread's CPU clock. The machine's speed drifts by up to 1.6x within
// minutes, so two benchmarks run one after the other see it at different
// speeds; paired, the drift falls on both variants alike.
#include <benchmark/benchmark.h>

#include <ctime>
#include <string>

namespace sfrida::test {

inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Each timing loop calls `before_pair`, then `a` and `b` (in alternating
/// order: a b, b a, ...), each timed on the thread's CPU clock. Sets the
/// counters A_ms and B_ms (CPU time per call) and `ratio` = B / A.
template <class Before, class A, class B>
void time_in_pairs(benchmark::State& state, const char* a_name, const char* b_name, Before before_pair, A a,
                   B b) {
  const auto timed = [](auto& f) {
    const double t0 = thread_cpu_seconds();
    f();
    return thread_cpu_seconds() - t0;
  };
  double a_s = 0.0, b_s = 0.0;
  bool a_first = true;
  for (auto _ : state) {
    before_pair();
    if (a_first) {
      a_s += timed(a);
      b_s += timed(b);
    } else {
      b_s += timed(b);
      a_s += timed(a);
    }
    a_first = !a_first;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters[std::string(a_name) + "_ms"] = 1e3 * a_s / n;
  state.counters[std::string(b_name) + "_ms"] = 1e3 * b_s / n;
  state.counters["ratio"] = b_s / a_s;
}

}  // namespace sfrida::test
