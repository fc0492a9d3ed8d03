#pragma once

#include <vector>

#include "wheelchair_hw/sensor_mount.h"

namespace wheelchair_hw {

// One LiDAR revolution in the sensor frame: beam i points at
// angle_min + i * angle_increment (counter-clockwise, REP-103). A beam with
// no return holds +inf (REP-117).
struct Scan {
  double stamp = 0.0;
  SensorMount mount;
  double angle_min = 0.0;
  double angle_increment = 0.0;
  double scan_time = 0.0;
  std::vector<float> ranges;
};

}  // namespace wheelchair_hw
