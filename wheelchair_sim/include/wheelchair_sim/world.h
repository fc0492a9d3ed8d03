#pragma once

#include <string>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_sim/obstacle_grid.h"
#include "wheelchair_hw/occupancy_grid.h"

namespace wheelchair_sim {

// What the simulator moves in. A 2D LiDAR at height z sees the slice of the
// world at z; the chair collides with anything between the floor and its top.
class World {
 public:
  virtual ~World() = default;
  virtual std::string name() const = 0;
  // Obstacles in the horizontal plane at height z (m above the floor).
  virtual const ObstacleGrid& sliceAt(double z) const = 0;
  // Obstacles the chair's footprint hits when it is `height` tall.
  virtual const ObstacleGrid& collisionGrid(double height) const = 0;
  // The map a user would see (for pictures and as SLAM reference).
  virtual const wheelchair_hw::OccupancyGrid& referenceMap() const = 0;
  // A start pose stated by the world file, if any.
  virtual bool defaultStart(wheelchair_hw::Pose2D& start) const = 0;
};

}  // namespace wheelchair_sim
