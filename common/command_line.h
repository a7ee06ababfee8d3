// What the command-line tools share: the usage-error type, strict number parsing that
// names the bad argument, and the top-level handler that turns errors into exit codes
// (2: bad usage or argument, 1: anything else that failed).
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace barn {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The value after option argv[*i] (advancing *i); throws UsageError when it is missing.
std::string OptionValue(int argc, char** argv, int* i);

// The whole of `text` as an integer in [min, max]; throws UsageError naming `what`.
long ParseInteger(const std::string& text, const std::string& what, long min, long max);
// The whole of `text` as a finite number; throws UsageError naming `what`.
double ParseNumber(const std::string& text, const std::string& what);

// Runs `body`; prints errors as "program: message" (with the usage for UsageError).
int RunCommandLine(const char* program, const char* usage, const std::function<int()>& body);

}  // namespace barn
