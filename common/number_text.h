// Numbers in messages as a person would write them: the shortest text that reads back as
// the same double ("0.05", "100", "1e-06"), not std::to_string's fixed six decimals
// ("0.050000", "0.000001").
#pragma once

#include <string>

namespace barn {

std::string NumberText(double value);

}  // namespace barn
