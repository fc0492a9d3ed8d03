#pragma once

#include <cstdint>

namespace slam_plugins {

// Settings every backend shares. Defaults are the dissertation's comparison
// settings: a scan is integrated after 0.5 m or 0.25 rad of motion, 30 particles.
struct SlamOptions {
  double linear_update = 0.5;    // m of odometry motion before the next integration
  double angular_update = 0.25;  // rad
  double max_range = 18.0;       // m; longer readings count as no return
  double min_range = 0.0;        // m; shorter readings are dropped
  double resolution = 0.05;      // m per map cell
  int particles = 30;            // particle filters
  int threads = 1;               // worker threads a backend may use
  bool use_odometry = true;      // false: scan matching alone (Hector-like)
  uint64_t seed = 1;             // for every random choice a backend makes
};

}  // namespace slam_plugins
