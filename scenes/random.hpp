#pragma once
// Deterministic, portable random numbers for every folder (header-only; the
// planner and the simulator include it without linking scenes/).
// std::*_distribution is implementation-defined, so the distributions here
// are written out: the same seed gives the same numbers on every platform.
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string_view>

namespace rappids {

/// SplitMix64 finaliser: a bijective 64-bit mix.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// 64-bit FNV-1a of a string: a stable hash for deriving seeds from names.
constexpr std::uint64_t fnv1a64(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

/// Derives a seed from a tuple of identifiers, e.g.
/// derive_seed({suite_seed, scene_id, episode_id, purpose}). Order matters.
constexpr std::uint64_t derive_seed(std::initializer_list<std::uint64_t> parts) {
  std::uint64_t h = 0x243f6a8885a308d3ULL;
  for (std::uint64_t p : parts) h = mix64(h ^ mix64(p));
  return h;
}

/// Named purposes for derive_seed, so streams for different uses never collide.
enum class SeedPurpose : std::uint64_t {
  kTreePositions = 1, kTreeShape = 2, kGround = 3, kBushes = 4,
  kDepthNoise = 10, kPlannerSampling = 20, kImuNoise = 30, kStateNoise = 31,
  kBootstrap = 40,
};
constexpr std::uint64_t purpose(SeedPurpose p) { return static_cast<std::uint64_t>(p); }

/// xoshiro256** generator seeded through SplitMix64. Cheap to copy.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    std::uint64_t z = seed;
    for (auto& s : s_) { z += 0x9e3779b97f4a7c15ULL; s = mix64(z); }
  }
  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0]; s_[3] ^= s_[1]; s_[1] ^= s_[2]; s_[0] ^= s_[3];
    s_[2] ^= t; s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n) for 0 < n <= 2^53.
  std::uint64_t below(std::uint64_t n) {
    const auto k = static_cast<std::uint64_t>(uniform() * static_cast<double>(n));
    return k < n ? k : n - 1;
  }
  /// Standard normal (Box-Muller; one value per call, no cached state).
  double normal() {
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  /// Poisson-distributed count with the given mean (Knuth for small means,
  /// a normal approximation rounded and clamped at 0 above 500).
  std::uint64_t poisson(double mean) {
    if (!(mean > 0.0)) return 0;
    if (mean > 500.0) {
      const double x = std::round(normal(mean, std::sqrt(mean)));
      return x < 0 ? 0 : static_cast<std::uint64_t>(x);
    }
    // Split the mean into chunks to keep exp(-chunk) well above underflow.
    std::uint64_t k = 0;
    double remaining = mean;
    while (remaining > 0.0) {
      const double chunk = remaining > 30.0 ? 30.0 : remaining;
      remaining -= chunk;
      const double limit = std::exp(-chunk);
      double p = uniform();
      while (p > limit) { ++k; p *= uniform(); }
    }
    return k;
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace rappids
