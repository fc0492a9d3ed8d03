#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_hw/polygon.h"
#include "wheelchair_hw/pose2d.h"

namespace wheelchair_nav {

// The part of a world the chair can reach from a start pose: a search over its
// configuration space (cell x heading), with the footprint checked as the
// simulator checks it (an obstacle or unknown cell whose centre is inside the
// footprint or within half a cell of its edge). A differential drive that turns
// on the spot can follow any path through free configurations, so the states
// found are exactly the reachable ones, up to the heading step.
class ReachableArea {
 public:
  struct Options {
    wheelchair_hw::Polygon footprint;  // base_link frame; empty: a point
    int headings = 72;                 // heading step 2 pi / headings
  };

  struct Result {
    // Free cells within the footprint's inscribed radius of a reachable
    // base_link position: what the chair's body sweeps for sure.
    std::vector<uint8_t> area;
    std::size_t area_cells = 0;
    std::vector<uint8_t> positions;  // cells where base_link can be, in some heading
    std::size_t position_cells = 0;
  };

  // Throws std::invalid_argument naming a bad option.
  explicit ReachableArea(Options options);

  // Empty when the start is off the world or the footprint does not fit there in any heading.
  Result compute(const wheelchair_hw::OccupancyGrid& world, const wheelchair_hw::Pose2D& start) const;

 private:
  Options options_;
};

}  // namespace wheelchair_nav
