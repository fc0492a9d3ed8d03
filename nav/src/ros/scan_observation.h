#pragma once

#include <sensor_msgs/LaserScan.h>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_nav/costmap.h"

namespace wheelchair_nav {

// A LaserScan as a costmap observation in the map frame, the sensor at `sensor`
// (map frame): returns within range are hits, the rest misses at range_max;
// NaN and returns below range_min are dropped.
Costmap::Observation observationFromScanMsg(const sensor_msgs::LaserScan& msg, const wheelchair_hw::Pose2D& sensor);

}  // namespace wheelchair_nav
