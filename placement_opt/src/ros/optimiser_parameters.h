#pragma once

#include <ros/node_handle.h>

#include <string>

namespace placement_opt {

// The Optimiser nodelet's private parameters, read and checked in one place.
struct OptimiserParameters {
  std::string config;                // ~config: an optimisation YAML (required)
  std::string out_dir;               // ~out_dir: where the store and the report go (required)
  int budget = 0;                    // ~budget: evaluations per optimiser; 0: the config's
  int workers = 1;                   // ~workers: evaluations in parallel (>= 1)
  std::string frame_id = "base_link";  // ~frame_id: the frame of ~best_markers

  // Throws wheelchair_hw::ConfigError naming "ROS parameters of <namespace>"
  // and the parameter ("~budget") when one is missing, of the wrong type or
  // out of range.
  static OptimiserParameters read(const ros::NodeHandle& private_nh);
};

}  // namespace placement_opt
