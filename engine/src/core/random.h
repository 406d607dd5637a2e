// Deterministic random numbers: one 64-bit Mersenne twister per purpose, seeded from
// the scene seed and a stream number, with our own uniform mapping (the standard
// distributions are implementation-defined, so their output could change with the
// library; this mapping cannot).
#pragma once

#include <cstdint>
#include <random>

namespace jammap {

enum class RandomStream : std::uint64_t { bottom_plate = 1, top_plate = 2, grains = 3 };

// The seed of a scene derived from a scene (the packing that plates are cut from):
// splitmix64 of the seed and a purpose tag, so its streams are not the scene's own.
inline std::uint64_t derived_seed(std::uint64_t seed, std::uint64_t purpose) {
  std::uint64_t z = seed + purpose * 0x9E3779B97F4A7C15ULL + 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

class Random {
 public:
  Random(std::uint64_t seed, RandomStream stream)
      : engine_(seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(stream)) {}
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace jammap
