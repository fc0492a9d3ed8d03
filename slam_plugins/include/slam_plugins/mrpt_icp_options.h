#pragma once

#include <string>

#include "wheelchair_hw/config_reader.h"

namespace slam_plugins {

// The ICP settings both MRPT backends expose (mrpt::slam::CICP::TConfigParams),
// read from the keys "icp_*" of the backend's section. SI units (radians).
// MRPT's ICP pairs each scan point with the nearest map point closer than
// threshold_dist + threshold_ang * (the point's range); every time it
// converges it shrinks both thresholds by `alfa` and iterates again, until
// threshold_dist falls below smallest_threshold_dist.
struct MrptIcpOptions {
  std::string algorithm = "classic";     // icp_algorithm: classic | levenberg_marquardt
  int max_iterations = 80;               // icp_max_iterations
  double threshold_dist = 0.5;           // icp_threshold_dist (m)
  double threshold_ang = 0.087;          // icp_threshold_ang (rad: 5 deg)
  double alfa = 0.8;                     // icp_alfa, in (0, 1)
  double smallest_threshold_dist = 0.05; // icp_smallest_threshold_dist (m)
  bool only_unique_robust = false;       // icp_only_unique_robust: one pairing per map point
  int decimation = 5;                    // icp_decimation: one scan point in N is paired

  // Reads the icp_* keys of `r` over `defaults`; throws wheelchair_hw::ConfigError naming the key.
  // The caller checks for unknown keys (it knows its own keys too).
  static MrptIcpOptions read(const wheelchair_hw::ConfigReader& r, const MrptIcpOptions& defaults);
};

}  // namespace slam_plugins
