// A named numeric field of a parameter struct, with its unit, its range and what it means:
// the one place where a parameter's bounds are written. The struct's Validate() checks its
// fields against these ranges, and the navigation parameter registry offers the same fields
// (with the same ranges) to --param and the tuning policy.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "common/number_text.h"

namespace barn {

template <class Params>
struct ParamField {
  std::string name;
  std::string unit;  // "m", "m/s", "1", ...
  double min = 0;    // inclusive, in `unit`
  double max = 0;    // inclusive, in `unit`
  std::string help;
  std::variant<double Params::*, int Params::*> member;

  bool integer() const { return std::holds_alternative<int Params::*>(member); }
  double Get(const Params& params) const {
    if (const auto* d = std::get_if<double Params::*>(&member)) return params.**d;
    return params.*std::get<int Params::*>(member);
  }
  // Stores `value` without checking it (CheckValue does).
  void Set(Params& params, double value) const {
    if (const auto* d = std::get_if<double Params::*>(&member))
      params.** d = value;
    else
      params.*std::get<int Params::*>(member) = static_cast<int>(value);
  }
  // Throws std::invalid_argument, naming `owner` ("TEB parameter"), the field, the range and
  // the value, when `value` is not finite, outside [min, max] or not whole for an integer.
  void CheckValue(double value, const std::string& owner) const {
    if (!std::isfinite(value) || value < min || value > max) {
      throw std::invalid_argument(owner + " " + name + " = " + NumberText(value) + " is outside [" +
                                  NumberText(min) + ", " + NumberText(max) + "] " + unit);
    }
    if (integer() && value != std::floor(value)) {
      throw std::invalid_argument(owner + " " + name + " must be an integer, got " +
                                  NumberText(value));
    }
  }
};

// Checks every field of `params` against its range (see ParamField::CheckValue).
template <class Params>
void CheckParamFields(const std::vector<ParamField<Params>>& fields, const Params& params,
                      const std::string& owner) {
  for (const ParamField<Params>& field : fields) field.CheckValue(field.Get(params), owner);
}

}  // namespace barn
