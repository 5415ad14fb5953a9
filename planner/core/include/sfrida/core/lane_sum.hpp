#pragma once
/// Sums in eight interleaved lanes, added up in a fixed order at the end: a
/// loop the compiler vectorises (a running sum of doubles it may not
/// reorder, so it would not), with the same bits in every vector width and
/// without vectors. Always inlined, so that a caller compiled for AVX2 runs
/// them in its own form.
#include <cstddef>
#include <span>

namespace sfrida {

/// The sum of v.
[[gnu::always_inline]] inline double lane_sum(std::span<const double> v) {
  constexpr std::size_t kLanes = 8;
  double acc[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= v.size(); i += kLanes)
    for (std::size_t b = 0; b < kLanes; ++b) acc[b] += v[i + b];
  double sum = ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
  for (; i < v.size(); ++i) sum += v[i];
  return sum;
}

/// The dot product of a and b (as long as the shorter).
[[gnu::always_inline]] inline double lane_dot(std::span<const double> a, std::span<const double> b) {
  constexpr std::size_t kLanes = 8;
  const std::size_t n = a.size() < b.size() ? a.size() : b.size();
  double acc[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (std::size_t l = 0; l < kLanes; ++l) acc[l] += a[i + l] * b[i + l];
  double sum = ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
  for (; i < n; ++i) sum += a[i] * b[i];
  return sum;
}

/// The sum of the squares of v.
[[gnu::always_inline]] inline double lane_sum_of_squares(std::span<const double> v) { return lane_dot(v, v); }

}  // namespace sfrida
