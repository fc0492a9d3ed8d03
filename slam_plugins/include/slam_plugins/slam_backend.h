#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "slam_plugins/slam_config.h"
#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/scan.h"
#include "wheelchair_hw/stamped_pose.h"

namespace slam_plugins {

// What SLAM cost so far (LaMa's Summary in spirit).
struct CostSummary {
  uint64_t scans = 0;            // addScan calls
  uint64_t integrations = 0;     // scans that updated the map
  uint64_t rejected_scans = 0;   // stamps going backwards, empty scans
  uint64_t invalid_ranges = 0;   // NaN or negative readings dropped
  double total_s = 0.0;          // wall time inside the backend
  double last_update_s = 0.0;
  double max_update_s = 0.0;
  uint64_t memory_bytes = 0;     // the backend's own estimate of its maps and state
};

// A 2D SLAM backend: scans from any number of LiDARs (each carries its mount
// pose) with the odometry pose at their stamps in, poses and a map out.
// Loaded with pluginlib as slam_plugins::SlamBackend, or by name through
// BackendRegistry in ROS-free code.
class SlamBackend {
 public:
  virtual ~SlamBackend() = default;
  virtual std::string name() const = 0;

  // Must be called once before the first scan. Throws
  // wheelchair_hw::ConfigError naming the key on an unknown key or bad value.
  virtual void configure(const SlamConfig& config) = 0;

  // One revolution of one LiDAR; `odometry` is odom -> base_link at scan.stamp.
  // Returns true when the scan was integrated into the map.
  virtual bool addScan(const wheelchair_hw::Scan& scan, const wheelchair_hw::Pose2D& odometry) = 0;

  // base_link in map after the last scan (the online estimate).
  virtual wheelchair_hw::Pose2D pose() const = 0;
  // map -> odom: pose() = mapToOdom() * odometry.
  virtual wheelchair_hw::Pose2D mapToOdom() const = 0;
  // The current map (can be costly: call it at a few Hz at most).
  virtual wheelchair_hw::OccupancyGrid map() const = 0;
  // The poses at every scan stamp so far as the backend now believes them:
  // full-SLAM backends revise the past (loop closure, best particle).
  virtual std::vector<wheelchair_hw::StampedPose> trajectory() const = 0;
  virtual CostSummary cost() const = 0;
};

}  // namespace slam_plugins
