#pragma once

#include <string>
#include <vector>

#include "wheelchair_hw/sensor_mount.h"
#include "wheelchair_hw/wheelchair_model.h"

namespace wheelchair_hw {

// Emits the chair as URDF text (Debian has no xacro): base_link on the floor
// under the drive axle, two drive wheels, and one fixed frame per LiDAR mount.
class UrdfWriter {
 public:
  static std::string write(const WheelchairModel& model, const std::vector<SensorMount>& sensors,
                           const std::string& robot_name = "wheelchair");
  // The wheels' links (side 0 left, 1 right) and their joints' origins in base_link (x, y, z).
  static std::string wheelLink(int side) { return side == 0 ? "left_wheel_link" : "right_wheel_link"; }
  static void wheelOrigin(double wheel_separation, double wheel_diameter, int side, double& x, double& y, double& z) {
    x = 0.0;
    y = (side == 0 ? 0.5 : -0.5) * wheel_separation;
    z = 0.5 * wheel_diameter;
  }
};

}  // namespace wheelchair_hw
