// The project's seeded random generator: SplitMix64, specified bit for bit so that every
// platform and standard library draws the same numbers from the same seed (std::
// distributions are implementation-defined and would break cross-machine determinism).
#pragma once

#include <cmath>
#include <cstdint>

namespace barn {

class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}

  uint64_t NextU64() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  // Uniform integer in [0, n); n > 0.
  uint64_t Below(uint64_t n) { return NextU64() % n; }
  // Standard normal by Box-Muller (no cached second value: one draw per call).
  double Normal() {
    double first, second;
    NormalPair(&first, &second);
    return first;
  }
  // Two independent standard normals from one Box-Muller draw.
  void NormalPair(double* first, double* second) {
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    *first = radius * std::cos(2.0 * M_PI * u2);
    *second = radius * std::sin(2.0 * M_PI * u2);
  }

 private:
  uint64_t state_;
};

// Mixes two numbers into one seed, e.g. a set's seed and a world's index.
inline uint64_t MixSeed(uint64_t a, uint64_t b) {
  Random random(a ^ (b * 0xd1b54a32d192ed03ULL + 0x8cb92ba72f3d8dd7ULL));
  return random.NextU64();
}

}  // namespace barn
