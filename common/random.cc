#include "common/random.h"

namespace barn::internal {

// Marsaglia and Tsang's table set-up for 128 layers of equal area v under exp(-x^2/2).
ZigguratTables::ZigguratTables() {
  const double m = 2147483648.0;  // 2^31: h is a signed 32-bit integer
  double d = 3.442619855899, previous = d;
  const double v = 9.91256303526217e-3;
  const double q = v / std::exp(-0.5 * d * d);
  k[0] = static_cast<uint32_t>((d / q) * m);
  k[1] = 0;
  w[0] = q / m;
  w[127] = d / m;
  f[0] = 1.0;
  f[127] = std::exp(-0.5 * d * d);
  for (int i = 126; i >= 1; --i) {
    d = std::sqrt(-2.0 * std::log(v / d + std::exp(-0.5 * d * d)));
    k[i + 1] = static_cast<uint32_t>((d / previous) * m);
    previous = d;
    f[i] = std::exp(-0.5 * d * d);
    w[i] = d / m;
  }
}

}  // namespace barn::internal
