#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "wheelchair_hw/base_driver.h"
#include "wheelchair_hw/lidar_driver.h"
#include "wheelchair_hw/sensor_mount.h"

namespace wheelchair_hw {

// A family of drivers that share one state, such as the simulator (one world
// under the base and every LiDAR). The Hw nodelet loads one by its pluginlib
// name (e.g. "wheelchair_sim/SimBackend"), so that wheelchair_hw does not
// depend on the package that provides it.
class DriverBackend {
 public:
  struct Settings {
    // The backend's own parameters (scalars as text), and how errors name them:
    // ConfigError(parameter_source, parameter_prefix + key, ...).
    std::map<std::string, std::string> parameters;
    std::string parameter_source;  // "ROS parameters of /hw"
    std::string parameter_prefix;  // "~sim/"
    std::string model;                // chair model YAML; "" for the default chair
    std::vector<SensorMount> mounts;  // one per LiDAR, in order
    double ticks_per_revolution = 4096.0;
    std::function<double()> clock;    // stamps, in seconds
  };

  virtual ~DriverBackend() = default;
  // Throws ConfigError naming the parameter or the file.
  virtual void configure(const Settings& settings) = 0;
  // The driver of settings.mounts[index]; the backend outlives it.
  virtual std::unique_ptr<LidarDriver> makeLidar(std::size_t index) = 0;
  virtual std::unique_ptr<BaseDriver> makeBase() = 0;
};

}  // namespace wheelchair_hw
