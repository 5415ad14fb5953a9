#pragma once
// The calling thread's CPU time, for benchmarks that time two variants in
// alternation inside one timing loop (the machine's speed drifts by up to
// 1.6x within minutes; paired, the drift falls on both variants alike).
#include <ctime>

namespace sfrida::test {

inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace sfrida::test
