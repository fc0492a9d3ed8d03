#pragma once

#include "wheelchair_sim/obstacle_grid.h"

namespace wheelchair_sim {

// Casts rays through an obstacle grid. Free space is crossed in jumps read
// from the distance field; near obstacles it walks cell by cell (exact grid
// traversal), so the range is the exact distance to the first obstacle cell
// boundary the ray crosses.
class RayCaster {
 public:
  explicit RayCaster(const ObstacleGrid& grid) : grid_(&grid) {}

  // Distance (m) from (x, y) along `angle` to the first obstacle, or +inf when
  // none lies within max_range. A ray starting inside an obstacle returns 0.
  double cast(double x, double y, double angle, double max_range) const;
  // Same, with a precomputed unit direction.
  double castDirection(double x, double y, double dir_x, double dir_y, double max_range) const;

  const ObstacleGrid& grid() const { return *grid_; }

 private:
  const ObstacleGrid* grid_;
};

}  // namespace wheelchair_sim
