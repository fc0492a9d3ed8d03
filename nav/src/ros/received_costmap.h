#pragma once

#include <nav_msgs/OccupancyGrid.h>

#include <memory>
#include <string>

#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_nav/costmap.h"

namespace wheelchair_nav {

// The Costmap nodelet's costmap, rebuilt from the grid it publishes: the same
// costs, with the whole Costmap API (footprint checks) on them.
class ReceivedCostmap {
 public:
  // False with `error` for a grid that cannot be read; the last good one stays.
  bool update(const nav_msgs::OccupancyGrid& msg, std::string& error);
  const Costmap* get() const { return costmap_.get(); }
  double stamp() const { return stamp_; }  // of the grid it holds (s)

 private:
  std::unique_ptr<Costmap> costmap_;
  double stamp_ = 0.0;
};

}  // namespace wheelchair_nav
