#pragma once

#include <vector>

#include "wheelchair_hw/polygon.h"
#include "wheelchair_hw/pose2d.h"
#include "wheelchair_sim/obstacle_grid.h"

namespace wheelchair_sim {

// Tells whether the chair's footprint at a pose touches an obstacle cell:
// a cell counts when its centre lies inside the footprint or within half a
// cell of its edges. Far from obstacles one distance-field lookup suffices.
class FootprintChecker {
 public:
  FootprintChecker(const ObstacleGrid& grid, const wheelchair_hw::Polygon& footprint);

  bool collides(const wheelchair_hw::Pose2D& pose) const;

 private:
  const ObstacleGrid* grid_;
  wheelchair_hw::Polygon footprint_;
  double radius_ = 0.0;  // of the footprint about base_link
};

}  // namespace wheelchair_sim
