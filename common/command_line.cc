#include "common/command_line.h"

#include <cmath>
#include <cstdio>

namespace barn {

std::string OptionValue(int argc, char** argv, int* i) {
  if (*i + 1 >= argc) throw UsageError(std::string(argv[*i]) + " needs a value");
  return argv[++*i];
}

long ParseInteger(const std::string& text, const std::string& what, long min, long max) {
  size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (const std::logic_error&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || value < min || value > max) {
    throw UsageError(what + " must be an integer in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "], got '" + text + "'");
  }
  return value;
}

double ParseNumber(const std::string& text, const std::string& what) {
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::logic_error&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || !std::isfinite(value)) {
    throw UsageError(what + " needs a number, got '" + text + "'");
  }
  return value;
}

int RunCommandLine(const char* program, const char* usage, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& error) {
    std::fprintf(stderr, "%s: %s\n%s", program, error.what(), usage);
    return 2;
  } catch (const std::invalid_argument& error) {  // a bad value inside an argument
    std::fprintf(stderr, "%s: %s\n", program, error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s\n", program, error.what());
    return 1;
  }
}

}  // namespace barn
