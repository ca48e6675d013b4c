// Numbers from the command line, checked: "--threads abc" or "--threads
// 99999999999" is a message and exit code 2, never an abort.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace caldem::app {

// A whole number in [min, max]; throws std::invalid_argument naming the option.
inline long long parse_whole(const std::string& option, const std::string& text, long long min, long long max) {
  errno = 0;
  char* end = nullptr;
  const long long v = text.empty() ? 0 : std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || v < min || v > max)
    throw std::invalid_argument(option + " wants a whole number from " + std::to_string(min) + " to " +
                                std::to_string(max) + ", not '" + text + "'");
  return v;
}

// A finite number in [min, max].
inline double parse_number(const std::string& option, const std::string& text, double min, double max) {
  char* end = nullptr;
  const double v = text.empty() ? 0.0 : std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v) || v < min || v > max)
    throw std::invalid_argument(option + " wants a number from " + std::to_string(min) + " to " + std::to_string(max) +
                                ", not '" + text + "'");
  return v;
}

inline constexpr int kMaxThreads = 1024;

}  // namespace caldem::app
