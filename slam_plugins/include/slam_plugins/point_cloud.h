#pragma once

#include <vector>

#include "wheelchair_hw/polygon.h"
#include "wheelchair_hw/pose2d.h"

namespace slam_plugins {

// The beams of one or more LiDARs in base_link at one instant, grouped by the
// sensor that took them, so that map updates can trace from each sensor.
struct PointCloud {
  struct Group {
    wheelchair_hw::Pose2D origin;                // the sensor in base_link
    std::vector<wheelchair_hw::Point2D> hits;     // endpoints of returns
    std::vector<wheelchair_hw::Point2D> misses;   // max-range endpoints of beams without a return
  };
  double stamp = 0.0;
  std::vector<Group> groups;

  std::size_t hitCount() const {
    std::size_t n = 0;
    for (const Group& g : groups) n += g.hits.size();
    return n;
  }
};

}  // namespace slam_plugins
