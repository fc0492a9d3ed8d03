#pragma once

#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>

#include <memory>
#include <string>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_nav/costmap.h"

namespace wheelchair_nav {

// A LaserScan as a costmap observation in the map frame, the sensor at `sensor`
// (map frame): returns within range are hits, the rest misses at range_max;
// NaN and returns below range_min are dropped.
Costmap::Observation observationFromScanMsg(const sensor_msgs::LaserScan& msg, const wheelchair_hw::Pose2D& sensor);

// The same with the sensor's pose in `frame` from tf at the scan's stamp
// (waiting up to 0.05 s); false when tf does not have it (not localised yet).
bool observationFromScanMsg(const tf2_ros::Buffer& tf, const std::string& frame, const sensor_msgs::LaserScan& msg,
                            Costmap::Observation& out);

// A costmap of `map`, made the first time, updated in place after.
void makeOrUpdateCostmap(std::unique_ptr<Costmap>& costmap, const wheelchair_hw::OccupancyGrid& map);

}  // namespace wheelchair_nav
