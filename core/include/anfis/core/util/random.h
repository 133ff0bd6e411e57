// A seeded random source whose sequence is the same on every platform and standard library.
//
// std::normal_distribution and friends are implementation-defined, so two machines could write
// different "identical" data sets. This generator uses SplitMix64 for the raw bits and its own
// transforms (53-bit uniform, Marsaglia's polar method for normals), so that the same seed gives
// the same numbers everywhere. Not for cryptography.
#pragma once

#include <cstdint>

namespace anfis {

class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}

  // Next raw 64 bits (SplitMix64).
  std::uint64_t NextU64();
  // Uniform in [0, 1).
  double Uniform();
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [lo, hi], without modulo bias.
  std::int64_t UniformInt(std::int64_t lo, std::int64_t hi);
  // Standard normal N(0, 1).
  double Normal();
  // Derives an independent stream (e.g. one per sensor) from this seed and a label.
  static std::uint64_t Derive(std::uint64_t seed, std::uint64_t stream);

 private:
  std::uint64_t state_;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace anfis
