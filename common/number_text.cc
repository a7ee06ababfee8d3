#include "common/number_text.h"

#include <charconv>
#include <system_error>

namespace barn {

std::string NumberText(double value) {
  char text[32];
  const std::to_chars_result end = std::to_chars(text, text + sizeof text, value);
  if (end.ec != std::errc()) return std::to_string(value);  // cannot happen for 32 characters
  return std::string(text, end.ptr);
}

}  // namespace barn
