#pragma once

#include <memory>
#include <string>
#include <vector>

#include "slam_plugins/slam_backend.h"

namespace slam_plugins {

// Creates backends by name in ROS-free code (the optimiser, benchmarks); the
// pluginlib export offers the same classes to ROS. The list of backends is in
// backend_registry.cpp.
class BackendRegistry {
 public:
  // Throws std::invalid_argument listing the known names.
  static std::unique_ptr<SlamBackend> create(const std::string& name);
  static std::vector<std::string> names();
};

}  // namespace slam_plugins
