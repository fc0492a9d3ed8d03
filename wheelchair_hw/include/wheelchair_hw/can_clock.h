#pragma once

#include <chrono>
#include <functional>

namespace wheelchair_hw {

// A time source in seconds; tests inject a simulated one.
using CanClock = std::function<double()>;

// Seconds on the monotonic clock.
inline double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace wheelchair_hw
