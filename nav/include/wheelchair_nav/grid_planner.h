#pragma once

#include <string>
#include <vector>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_nav/costmap.h"

namespace wheelchair_nav {

// Dijkstra or A* over the costmap's cells, 8-connected (no corner cutting),
// for the chair's centre. A step costs its length times
// (1 + cost_weight * cost / 252), so the octile distance is an admissible,
// consistent A* heuristic and both algorithms find equal-cost paths.
class GridPlanner {
 public:
  enum class Algorithm { kDijkstra, kAStar };

  struct Options {
    Algorithm algorithm = Algorithm::kAStar;
    // Weight of the costmap cost against distance; 0 gives the shortest path.
    double cost_weight = 3.0;
    // Cells of this cost or more are blocked (1..254). 253, the inscribed cost,
    // keeps the centre out of cells where the chair would touch an obstacle.
    int lethal_cost = Costmap::kInscribed;
    // Whether unknown cells (255) may be crossed, and at which cost (0..252).
    bool allow_unknown = false;
    int unknown_cost = 128;
    // Shortcuts the cell path where a straight line stays on cells no costlier
    // than the stretch it replaces, then resamples it at the map resolution.
    bool smooth = true;
  };

  struct Result {
    bool ok = false;
    std::string reason;  // why not, when !ok
    // Map frame, from start to goal, headings along the path and the goal's at the end.
    std::vector<wheelchair_hw::Pose2D> path;
    double length_m = 0.0;
    double cost = 0.0;  // the search's cost of the cell path
    int expanded = 0;   // cells taken off the open list
    double time_s = 0.0;
  };

  // Throws std::invalid_argument naming a bad option.
  GridPlanner() : GridPlanner(Options()) {}
  explicit GridPlanner(Options options);

  // Never throws for bad poses: they give !ok with a reason.
  Result plan(const Costmap& costmap, const wheelchair_hw::Pose2D& start, const wheelchair_hw::Pose2D& goal) const;

  const Options& options() const { return options_; }

 private:
  Options options_;
};

}  // namespace wheelchair_nav
