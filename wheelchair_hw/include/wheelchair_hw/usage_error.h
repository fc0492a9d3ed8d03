#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace wheelchair_hw {

// A bad command line: every tool prints it with its usage and exits 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;

  // The integer `text` given to `flag`, at least `min`; a UsageError naming both otherwise.
  static long long integer(const std::string& flag, const std::string& text, long long min) {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno != 0 || v < min) {
      throw UsageError(flag + ": '" + text + "' is not an integer >= " + std::to_string(min));
    }
    return v;
  }

  // "on" (true) or "off" (false) given to `flag`; a UsageError naming it otherwise.
  static bool onOff(const std::string& flag, const std::string& text) {
    if (text != "on" && text != "off") throw UsageError(flag + ": '" + text + "' is not on or off");
    return text == "on";
  }

  // The finite number `text` given to `flag`, above 0; a UsageError naming both otherwise.
  static double positiveNumber(const std::string& flag, const std::string& text) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v) || v <= 0.0) {
      throw UsageError(flag + ": '" + text + "' is not a finite number > 0");
    }
    return v;
  }

  // The finite number `text` given to `flag`, 0 or above; a UsageError naming both otherwise.
  static double nonNegativeNumber(const std::string& flag, const std::string& text) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v) || v < 0.0) {
      throw UsageError(flag + ": '" + text + "' is not a finite number >= 0");
    }
    return v;
  }
};

}  // namespace wheelchair_hw
