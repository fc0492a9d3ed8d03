#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wheelchair_hw/polygon.h"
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

  // The search's cost from `start` to every cell (row-major like the
  // costmap; infinity where no path goes), with the options' step rules: with
  // cost_weight 0, the length of the shortest way there (m). Empty when the
  // start is off the map or not finite; the start's own cell may be blocked.
  std::vector<double> costsFrom(const Costmap& costmap, const wheelchair_hw::Point2D& start) const;

  const Options& options() const { return options_; }

 private:
  // Step factor per cost value (negative: blocked).
  void stepFactors(double factor[256]) const;
  // Dijkstra / A* from s_index until g_index is closed (or every cell, with g_index -1).
  int search(const Costmap& costmap, int32_t s_index, int32_t g_index, const double factor[256], std::vector<double>& g,
             std::vector<int32_t>* parent) const;

  Options options_;
};

}  // namespace wheelchair_nav
