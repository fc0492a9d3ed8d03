#pragma once

#include <vector>

#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_hw/polygon.h"
#include "wheelchair_hw/pose2d.h"

namespace wheelchair_nav {

// Frontiers as explore_lite finds them: a frontier cell is unknown with a free
// 4-neighbour (free: known and below occupied_threshold). A breadth-first
// search over free cells from the robot (or the nearest free cell) collects the
// frontier cells it touches, grouped by 8-connectivity. Only frontiers
// reachable through free space are found.
class FrontierSearch {
 public:
  struct Options {
    // Map values >= this (1..100) are occupied.
    int occupied_threshold = 65;
    // Smaller frontiers (cells * resolution, m) are dropped.
    double min_frontier_size = 0.5;
    // cost = potential_scale * min_distance - gain_scale * size_m (both in m).
    // explore_lite multiplies its distance by the map resolution too, so its
    // default potential_scale of 3 on a 0.05 m map is this default of 0.15.
    double potential_scale = 0.15;
    double gain_scale = 1.0;
    // The distance in the cost: false, the straight line from the robot to
    // the frontier's nearest cell (explore_lite's); true, the way there
    // through free space (4-connected steps of the search), so that a frontier
    // behind a wall is as far as the way round it.
    bool path_distance = false;
  };

  struct Frontier {
    int size = 0;         // cells
    double size_m = 0.0;  // size * resolution
    wheelchair_hw::Point2D centroid;
    wheelchair_hw::Point2D nearest;  // the frontier cell nearest the robot
    double min_distance = 0.0;       // robot to `nearest` (m, straight line)
    double path_distance = 0.0;      // robot to the frontier through free space (m, 4-connected steps)
    double cost = 0.0;
    std::vector<wheelchair_hw::Point2D> points;  // cell centres
  };

  // Throws std::invalid_argument naming a bad option.
  FrontierSearch() : FrontierSearch(Options()) {}
  explicit FrontierSearch(Options options);

  // Frontiers by cost, lowest first; empty when there is no free cell.
  // Throws std::invalid_argument for an empty map or a robot pose that is not
  // finite or off the map.
  std::vector<Frontier> search(const wheelchair_hw::OccupancyGrid& map, const wheelchair_hw::Pose2D& robot) const;

  const Options& options() const { return options_; }
  // A frontier's cost: potential_scale * distance_m - gain_scale * size_m.
  double cost(double distance_m, double size_m) const {
    return options_.potential_scale * distance_m - options_.gain_scale * size_m;
  }

 private:
  Options options_;
};

}  // namespace wheelchair_nav
