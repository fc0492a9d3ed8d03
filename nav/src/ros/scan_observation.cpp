#include "scan_observation.h"

#include <cmath>

namespace wheelchair_nav {

Costmap::Observation observationFromScanMsg(const sensor_msgs::LaserScan& msg, const wheelchair_hw::Pose2D& sensor) {
  Costmap::Observation o;
  o.origin = {sensor.x, sensor.y};
  for (std::size_t i = 0; i < msg.ranges.size(); ++i) {
    const float r = msg.ranges[i];
    const double a = msg.angle_min + i * msg.angle_increment;
    if (std::isnan(r) || r < msg.range_min) continue;
    const bool hit = std::isfinite(r) && r < msg.range_max;
    const double d = hit ? r : msg.range_max;
    double x = 0, y = 0;
    sensor.transformPoint(d * std::cos(a), d * std::sin(a), x, y);
    (hit ? o.hits : o.misses).push_back({x, y});
  }
  return o;
}

}  // namespace wheelchair_nav
