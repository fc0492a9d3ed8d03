#pragma once

#include <functional>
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
  using Factory = std::function<std::unique_ptr<SlamBackend>()>;

  // Throws std::invalid_argument listing the known names, or naming the
  // library a known backend lives in when that library has not added it.
  static std::unique_ptr<SlamBackend> create(const std::string& name);
  // Every name a configuration may use, including backends of libraries
  // slam_core does not link (slam_mrpt: MRPT), whether added yet or not.
  static std::vector<std::string> names();
  // For a library of its own (slam_mrpt: MrptBackends::registerAll()): makes
  // create(name) work; replaces an earlier factory of that name. Thread-safe.
  static void add(const std::string& name, Factory factory);
};

}  // namespace slam_plugins
