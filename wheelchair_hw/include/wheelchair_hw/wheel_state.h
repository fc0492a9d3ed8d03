#pragma once

#include <cstdint>

namespace wheelchair_hw {

// Encoder reading of the two drive wheels at one instant.
struct WheelState {
  double stamp = 0.0;
  int64_t left_ticks = 0;
  int64_t right_ticks = 0;
  double left_velocity = 0.0;   // rad/s of the wheel
  double right_velocity = 0.0;  // rad/s of the wheel
  bool has_ticks = false;
  bool has_velocities = false;
};

// Wheel velocity command (rad/s of each wheel).
struct WheelCommand {
  double left_velocity = 0.0;
  double right_velocity = 0.0;
};

}  // namespace wheelchair_hw
