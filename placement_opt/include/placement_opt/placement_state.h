#pragma once

#include <string>
#include <vector>

#include "placement_opt/sensor_gene.h"

namespace placement_opt {

// A candidate: the genes of 1 to 4 LiDARs. Sensor order does not matter, so a
// state is kept canonical (genes sorted), and permuted duplicates are one state
// with one key.
struct PlacementState {
  std::vector<SensorGene> sensors;

  void canonicalize();
  // A stable text key of the canonical state (values rounded to the grid's 1e-6).
  std::string key() const;
  // "(s, yaw, fov, range[, z][, res])" per sensor, as the dissertation writes them.
  std::string describe() const;
  bool operator==(const PlacementState& o) const { return key() == o.key(); }
};

}  // namespace placement_opt
