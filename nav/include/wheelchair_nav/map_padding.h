#pragma once

#include "wheelchair_hw/occupancy_grid.h"

namespace wheelchair_nav {

// The map grown with unknown cells to hold a margin (m) round (x, y), on the
// same cell grid. A SLAM map only spans what the sensors saw, which need not
// hold the chair itself (a forward-looking LiDAR does not see under it).
wheelchair_hw::OccupancyGrid padToInclude(const wheelchair_hw::OccupancyGrid& map, double x, double y, double margin);

// Whether the map already holds that margin round (x, y): padToInclude would not change it.
bool holdsWithMargin(const wheelchair_hw::OccupancyGrid& map, double x, double y, double margin);

}  // namespace wheelchair_nav
