#include "scan_observation.h"

#include <cmath>

#include "wheelchair_hw/ros_conversions.h"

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

bool observationFromScanMsg(const tf2_ros::Buffer& tf, const std::string& frame, const sensor_msgs::LaserScan& msg,
                            Costmap::Observation& out) {
  geometry_msgs::TransformStamped t;
  try {
    t = tf.lookupTransform(frame, msg.header.frame_id, msg.header.stamp, ros::Duration(0.05));
  } catch (const tf2::TransformException&) {
    return false;
  }
  out = observationFromScanMsg(msg, wheelchair_hw::fromTransformMsg(t.transform));
  return true;
}

void makeOrUpdateCostmap(std::unique_ptr<Costmap>& costmap, const wheelchair_hw::OccupancyGrid& map) {
  if (!costmap) {
    costmap = std::make_unique<Costmap>(map);
  } else {
    costmap->setMap(map);
  }
}

}  // namespace wheelchair_nav
