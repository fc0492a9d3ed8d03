#pragma once

#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_hw/polygon.h"
#include "wheelchair_hw/pose2d.h"

namespace wheelchair_nav {

// The map grown with unknown cells to hold a margin (m) round (x, y), on the
// same cell grid. A SLAM map only spans what the sensors saw, which need not
// hold the chair itself (a forward-looking LiDAR does not see under it).
wheelchair_hw::OccupancyGrid padToInclude(const wheelchair_hw::OccupancyGrid& map, double x, double y, double margin);

// Whether the map already holds that margin round (x, y): padToInclude would not change it.
bool holdsWithMargin(const wheelchair_hw::OccupancyGrid& map, double x, double y, double margin);

// Unknown cells under the chair's footprint (base_link) at `pose` become free:
// the chair stands there, though its LiDARs cannot see the floor under it (as
// costmap_2d's footprint clearing). Known cells are left alone. True if any changed.
bool clearUnknownUnderFootprint(wheelchair_hw::OccupancyGrid& map, const wheelchair_hw::Polygon& footprint,
                                const wheelchair_hw::Pose2D& pose);

}  // namespace wheelchair_nav
