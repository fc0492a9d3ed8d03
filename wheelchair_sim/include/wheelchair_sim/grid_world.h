#pragma once

#include "wheelchair_hw/map_file.h"
#include "wheelchair_sim/world.h"

namespace wheelchair_sim {

// A 2D world from an occupancy grid: every height sees the same walls.
class GridWorld : public World {
 public:
  GridWorld(std::string name, wheelchair_hw::OccupancyGrid grid, const wheelchair_hw::MapMetadata* metadata = nullptr);
  // Loads a map_server YAML.
  static GridWorld load(const std::string& yaml_path);

  std::string name() const override { return name_; }
  const ObstacleGrid& sliceAt(double) const override { return obstacles_; }
  const ObstacleGrid& collisionGrid(double) const override { return obstacles_; }
  const wheelchair_hw::OccupancyGrid& referenceMap() const override { return grid_; }
  bool defaultStart(wheelchair_hw::Pose2D& start) const override;

 private:
  std::string name_;
  wheelchair_hw::OccupancyGrid grid_;
  ObstacleGrid obstacles_;
  bool has_start_ = false;
  wheelchair_hw::Pose2D start_;
};

}  // namespace wheelchair_sim
