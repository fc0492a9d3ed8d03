#pragma once

#include <string>
#include <vector>

#include "slam_plugins/dataset.h"

namespace slam_plugins {

// Reads a rosbag into a Dataset: every sensor_msgs/LaserScan topic (or the
// ones asked for), odometry from tf odom -> base_link (else nav_msgs/Odometry
// on /odom) interpolated at each scan stamp, the mounts from tf_static
// base_link -> laser frames, and ground truth from /ground_truth when present.
// Readings at or beyond range_max become +inf (no return). A scan whose
// range count does not match its angles, or whose stamp goes backwards, is
// skipped and counted with a note. Unreadable or truncated bags throw
// wheelchair_hw::ConfigError naming the file.
class BagDataset {
 public:
  struct Options {
    std::vector<std::string> scan_topics;  // empty: every LaserScan topic
    std::string odom_frame = "odom";
    std::string base_frame = "base_link";
    std::string odom_topic = "/odom";
    std::string ground_truth_topic = "/ground_truth";
    double max_odometry_gap = 1.0;  // s; a scan further from any odometry sample is skipped
  };

  static Dataset load(const std::string& path, const Options& options);
};

}  // namespace slam_plugins
