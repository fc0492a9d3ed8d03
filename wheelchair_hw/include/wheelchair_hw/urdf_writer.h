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
};

}  // namespace wheelchair_hw
