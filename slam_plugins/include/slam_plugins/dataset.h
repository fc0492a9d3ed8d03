#pragma once

#include <string>
#include <vector>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/scan.h"
#include "wheelchair_hw/stamped_pose.h"

namespace slam_plugins {

// A recorded drive ready for a backend: every scan (time-ordered, each with
// its mount) with the odometry pose at its stamp, and ground truth when known
// (simulated runs). ROS-free; BagDataset fills it from a rosbag.
struct Dataset {
  std::string name;
  std::vector<wheelchair_hw::Scan> scans;
  std::vector<wheelchair_hw::Pose2D> odometry;  // odom -> base_link at scans[i].stamp
  std::vector<wheelchair_hw::StampedPose> ground_truth;
  std::vector<wheelchair_hw::StampedPose> odometry_track;  // every odometry sample, for plots

  // What was left out while reading, and why.
  std::size_t skipped_scans = 0;
  std::vector<std::string> notes;

  double duration() const { return scans.empty() ? 0.0 : scans.back().stamp - scans.front().stamp; }
};

}  // namespace slam_plugins
