#pragma once
/// Wall-time measurement for the stage breakdowns of timings.json
/// (docs/performance.md). Wall times vary run to run, so they never reach
/// report.json or any output that must be byte-identical.
#include <chrono>

namespace sfrida {

using SteadyClock = std::chrono::steady_clock;

/// Seconds from `t0` to now.
inline double seconds_since(SteadyClock::time_point t0) {
  return std::chrono::duration<double>(SteadyClock::now() - t0).count();
}

/// Adds the seconds since `t` to `total` and restarts `t` at now, so that
/// consecutive stages can be timed with one clock reading each.
inline void lap(SteadyClock::time_point& t, double& total) {
  const auto now = SteadyClock::now();
  total += std::chrono::duration<double>(now - t).count();
  t = now;
}

}  // namespace sfrida
