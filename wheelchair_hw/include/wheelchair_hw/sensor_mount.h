#pragma once

#include <string>

#include "wheelchair_hw/pose2d.h"

namespace wheelchair_hw {

// Where a 2D LiDAR sits on the chair and what it can see. Angles in radians,
// in base_link; the scan is centred on `yaw` and spans `fov`.
struct SensorMount {
  std::string name = "laser";
  double x = 0.0;
  double y = 0.0;
  double z = 0.24;
  double yaw = 0.0;
  double fov = M_PI;
  double min_range = 0.15;
  double max_range = 18.0;
  int beams = 360;
  double rate_hz = 10.0;
  double noise_std = 0.03;

  Pose2D pose() const { return {x, y, yaw}; }
  double angleMin() const { return -0.5 * fov; }
  // A full circle does not repeat its first beam; a partial FOV includes both ends.
  double angleIncrement() const {
    if (beams <= 1) return 0.0;
    return fullCircle() ? fov / beams : fov / (beams - 1);
  }
  bool fullCircle() const { return fov >= 2.0 * M_PI - 1e-9; }
  // The frame id of this sensor in the tf tree.
  std::string frameId() const { return name + "_link"; }
};

}  // namespace wheelchair_hw
