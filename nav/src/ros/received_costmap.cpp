#include "received_costmap.h"

#include "wheelchair_hw/ros_conversions.h"
#include "scan_observation.h"

namespace wheelchair_nav {

bool ReceivedCostmap::update(const nav_msgs::OccupancyGrid& msg, std::string& error) {
  try {
    const wheelchair_hw::OccupancyGrid map = Costmap::mapFromCostGrid(wheelchair_hw::fromOccupancyGridMsg(msg));
    makeOrUpdateCostmap(costmap_, map);
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
  stamp_ = msg.header.stamp.toSec();
  return true;
}

}  // namespace wheelchair_nav
