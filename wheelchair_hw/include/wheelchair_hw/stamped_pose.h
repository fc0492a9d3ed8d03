#pragma once

#include "wheelchair_hw/pose2d.h"

namespace wheelchair_hw {

// A pose with its time in seconds (simulated or ROS time).
struct StampedPose {
  double stamp = 0.0;
  Pose2D pose;
};

}  // namespace wheelchair_hw
