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
  // Standard normal by the ziggurat method (Marsaglia and Tsang 2000, 128 layers, with
  // the layer index and the value drawn from separate bits as Doornik 2005 recommends):
  // one 64-bit draw and a multiply in 98.8 % of calls, a few times cheaper than
  // Box-Muller's log and sine, which matters for 720 noisy beams at 50 Hz.
  double Normal();

 private:
  uint64_t state_;
};

namespace internal {
// The ziggurat's tables, computed once (on first use, thread-safe). Inline so that a draw
// pays only the initialisation guard's test, not a call: 720 draws a scan at 50 Hz.
struct ZigguratTables {
  uint32_t k[128];
  double w[128];
  double f[128];
  ZigguratTables();
};
inline const ZigguratTables& Ziggurat() {
  static const ZigguratTables tables;
  return tables;
}
}  // namespace internal

inline double Random::Normal() {
  const internal::ZigguratTables& t = internal::Ziggurat();
  constexpr double kTail = 3.442619855899;  // start of the tail beyond the last layer
  for (;;) {
    const uint64_t bits = NextU64();
    const int32_t h = static_cast<int32_t>(static_cast<uint32_t>(bits >> 32));
    const int layer = static_cast<int>(bits & 127);
    const uint32_t magnitude =
        h < 0 ? static_cast<uint32_t>(-static_cast<int64_t>(h)) : static_cast<uint32_t>(h);
    const double x = h * t.w[layer];
    if (magnitude < t.k[layer]) return x;  // inside the layer's rectangle
    if (layer == 0) {                      // the tail: Marsaglia's exponential rejection
      double tail, y;
      do {
        tail = -std::log(1.0 - Uniform()) / kTail;
        y = -std::log(1.0 - Uniform());
      } while (y + y < tail * tail);
      return h > 0 ? kTail + tail : -kTail - tail;
    }
    // The wedge between the rectangle and the density.
    if (t.f[layer] + Uniform() * (t.f[layer - 1] - t.f[layer]) < std::exp(-0.5 * x * x)) return x;
  }
}

// Mixes two numbers into one seed, e.g. a set's seed and a world's index.
inline uint64_t MixSeed(uint64_t a, uint64_t b) {
  Random random(a ^ (b * 0xd1b54a32d192ed03ULL + 0x8cb92ba72f3d8dd7ULL));
  return random.NextU64();
}

}  // namespace barn
