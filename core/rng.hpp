#pragma once
// Counter-based random numbers: each draw is a pure function of (seed, id, stream),
// so a particle (or bond) draws the same numbers whichever rank owns it and however
// many ranks there are (style.md lesson 5). splitmix64 finaliser as the mixer.
#include <cmath>
#include <cstdint>
#include <numbers>

namespace rockdem::rng {

inline std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

inline std::uint64_t bits(std::uint64_t seed, std::uint64_t id, std::uint64_t stream) {
  return mix(mix(mix(seed) ^ id) ^ (stream * 0xd6e8feb86659fd93ULL));
}

// Uniform in [0, 1).
inline double uniform(std::uint64_t seed, std::uint64_t id, std::uint64_t stream) {
  return static_cast<double>(bits(seed, id, stream) >> 11) * 0x1.0p-53;
}

// Standard normal by Box-Muller over two streams (2*stream, 2*stream+1).
inline double normal(std::uint64_t seed, std::uint64_t id, std::uint64_t stream) {
  const double u1 = 1.0 - uniform(seed, id, 2 * stream);  // (0, 1]
  const double u2 = uniform(seed, id, 2 * stream + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace rockdem::rng
