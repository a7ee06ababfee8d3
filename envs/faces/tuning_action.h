// The tuning face's parameterisation: which parameters its action sets and their ranges,
// and how an action component in [-1, 1] becomes a parameter's value. The tuning face, the
// frozen tuning policy and the tuning observation's "params" key all read it.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace barn {

struct TuningAction {
  std::vector<std::string> params;
  std::vector<double> low, high;
  std::vector<bool> integer;  // integer parameters (vx_samples, ...) take the nearest whole value
  // Parameter i's value (param units) for an action component a in [-1, 1]: linear from
  // low (-1) to high (+1).
  double Value(size_t i, double a) const {
    const double value = low[i] + (a + 1.0) / 2.0 * (high[i] - low[i]);
    return i < integer.size() && integer[i] ? std::round(value) : value;
  }
};

}  // namespace barn
