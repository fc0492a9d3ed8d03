#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "slam_plugins/slam_options.h"
#include "wheelchair_hw/config_reader.h"

namespace slam_plugins {

// What a backend is configured from: the shared options, the plugin's name
// and its own section of keys. A YAML file looks like
//   plugin: likelihood_field
//   max_range: 18
//   likelihood_field: {sigma: 0.05}
// The nodelet builds the same from ROS parameters.
struct SlamConfig {
  std::string plugin = "likelihood_field";
  SlamOptions options;
  // The plugin's own section (a YAML map, possibly empty) and where it came from.
  YAML::Node params = YAML::Node(YAML::NodeType::Map);
  std::string source = "<defaults>";

  // A ConfigReader over the plugin's own keys, with error paths "<plugin>.<key>".
  wheelchair_hw::ConfigReader backendReader() const;

  // Throws wheelchair_hw::ConfigError naming the file and key on bad input.
  static SlamConfig load(const std::string& file);
  static SlamConfig parse(const YAML::Node& root, const std::string& source);
};

}  // namespace slam_plugins
