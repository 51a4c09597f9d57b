#pragma once

#include <cstdint>
#include <random>

namespace graspless::planner {

// Deterministic random numbers: std::mt19937_64 is specified bit for bit, but the standard
// distributions are not, so the same seed could give other plans with another standard library.
// These conversions are fixed.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n > 0, without modulo bias.
  std::uint64_t below(std::uint64_t n);
  bool chance(double probability) { return uniform() < probability; }

 private:
  std::mt19937_64 engine_;
};

// A well-mixed seed for trial `index` of a run seeded with `seed` (SplitMix64 finaliser), so trial
// seeds do not depend on how trials are spread over threads.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t index);

}  // namespace graspless::planner
