#pragma once

#include <string>
#include <vector>

#include "slam_plugins/ate.h"
#include "slam_plugins/dataset.h"
#include "slam_plugins/global_error.h"
#include "slam_plugins/relative_error.h"
#include "slam_plugins/slam_backend.h"

namespace slam_plugins {

// Runs one backend over a recorded drive as fast as it goes, samples its CPU
// and memory, scores the revised (and the online) trajectory, and writes the
// results. ROS-free: slam_eval and slam_compare call it.
class SlamEvaluation {
 public:
  struct Options {
    std::string relations_file;  // Kümmerle relations; empty: none
    std::string out_dir;         // empty: write nothing
    double tolerance_s = 0.1;    // relation stamp look-up
    double rpe_delta_s = 0.5;    // relations from ground truth when there is one
    double resource_period_s = 0.1;
  };

  struct Result {
    std::string json;  // the tool's last line
    double data_s = 0.0;
    double wall_s = 0.0;
    // User + system CPU seconds of the whole process (every thread, from
    // getrusage) over the same span as wall_s: on a shared machine data_s /
    // cpu_s is the real-time factor that other processes do not disturb.
    double cpu_s = 0.0;
    double peak_rss_mb = 0.0;
    double mean_cpu_percent = 0.0;
    bool has_relations = false;
    RelativeErrorResult relations;         // of the revised trajectory
    RelativeErrorResult relations_online;  // of the online one
    bool has_ground_truth = false;
    AteResult ate;
    GlobalErrorResult global;
    RelativeErrorResult rpe;  // vs ground truth every rpe_delta_s
    // In the SLAM map frame, or with ground truth in the world frame: the
    // map frame moved by `anchor` so that the first pose is the true start.
    std::vector<wheelchair_hw::StampedPose> online, revised;
    wheelchair_hw::Pose2D anchor;  // world <- map (identity without ground truth)
  };

  // Throws wheelchair_hw::ConfigError for a bad relations file, and
  // std::runtime_error when outputs cannot be written.
  static Result run(SlamBackend& backend, const std::string& plugin, const Dataset& data, const Options& options);
};

}  // namespace slam_plugins
