#pragma once

#include <string>
#include <vector>

#include "placement_opt/sim_slam_objective.h"
#include "placement_opt/state_space.h"

namespace placement_opt {

// An optimisation as a YAML file (placement_opt/config/use_case_*.yaml):
//   space:     sensors, perimeter/orientation (free or fixed), fov, range, z,
//              beams_per_deg ({min, max, step} or {fixed}), forbidden [[from, to], ...]
//   objective: worlds, circuits, metric, repeats, seed, trajectory, noise,
//              global_every_s, sensor {rate_hz, noise_std, min_range}
//   slam:      a SLAM configuration (slam_plugins::SlamConfig)
//   optimiser: {name, seed, <the optimiser's own keys>} or a list of them
//   budget, threshold (a "good" score, the dissertation's 13), model (a chair YAML)
// Every error is a ConfigError naming the file and the key path.
struct OptimiseConfig {
  struct OptimiserEntry {
    std::string name;
    uint64_t seed = 1;
    YAML::Node options = YAML::Node(YAML::NodeType::Map);  // the optimiser's own keys
  };

  std::string file;
  std::string description;
  StateSpace::Options space;
  SimSlamObjective::Options objective;
  std::vector<OptimiserEntry> optimisers;
  std::size_t budget = 1000;
  double threshold = 13.0;

  static OptimiseConfig load(const std::string& file);
  static OptimiseConfig parse(const std::string& yaml_text, const std::string& file);
};

}  // namespace placement_opt
