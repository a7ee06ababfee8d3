// TEB's penalty functions (teb_local_planner penalties.h), written from their definitions.
#pragma once

#include <cmath>

namespace barn::teb {

// Interval [-a, a] with margin eps: how far x lies outside [-(a - eps), a - eps].
inline double PenaltyBoundToInterval(double x, double a, double eps) {
  if (x < -a + eps) return -x - (a - eps);
  if (x <= a - eps) return 0.0;
  return x - (a - eps);
}

// Interval [a, b] with margin eps.
inline double PenaltyBoundToInterval(double x, double a, double b, double eps) {
  if (x < a + eps) return a + eps - x;
  if (x <= b - eps) return 0.0;
  return x - (b - eps);
}

// Lower bound a with margin eps.
inline double PenaltyBoundFromBelow(double x, double a, double eps) {
  return x >= a + eps ? 0.0 : a + eps - x;
}

inline double FastSigmoid(double x) { return x / (1.0 + std::abs(x)); }

}  // namespace barn::teb
