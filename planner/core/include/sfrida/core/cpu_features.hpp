#pragma once
/// What the CPU the program runs on offers, for the loops that have a vector
/// form beside their plain one (the two give the same bits).

namespace sfrida {

/// Whether the CPU has AVX2. Asked once; the answer cannot change while the
/// program runs.
inline bool cpu_has_avx2() {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
}

}  // namespace sfrida
