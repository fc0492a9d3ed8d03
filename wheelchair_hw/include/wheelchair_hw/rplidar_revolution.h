#pragma once

#include <cstdint>
#include <vector>

namespace wheelchair_hw {

// One measurement as the device reports it: clockwise angle in degrees
// [0, 360), distance in mm (0 = no return).
struct RplidarSample {
  float angle_deg = 0.0f;
  float distance_mm = 0.0f;
  uint8_t quality = 0;
};

// The samples of one 360° turn, in the order measured; `stamp` is the time
// given with the bytes that completed it.
struct RplidarRevolution {
  std::vector<RplidarSample> samples;
  double stamp = 0.0;
};

}  // namespace wheelchair_hw
