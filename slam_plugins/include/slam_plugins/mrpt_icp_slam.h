#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "slam_plugins/mrpt_icp_options.h"
#include "slam_plugins/slam_backend_base.h"

namespace slam_plugins {

// Backend "mrpt_icp" (library slam_mrpt): a thin wrapper of MRPT 2's
// mrpt::slam::CMetricMapBuilderICP, a baseline for the project's own
// backends. Online, non-probabilistic: every integration (the base's motion
// gate) hands MRPT the odometry increment since the last one and the cloud
// (one CObservation2DRangeScan per LiDAR); MRPT aligns the scans with ICP
// against its points map and inserts them into the points map and an
// occupancy grid, which map() returns. MRPT's own insertion and localisation
// distances are 0, so it processes every integration; it does refuse (keeps
// odometry, inserts nothing) a match with ICP goodness at or below
// min_goodness. Between integrations the pose follows odometry.
//
// Needs odometry (use_odometry: false is a configuration error). Not created
// by BackendRegistry until MrptBackends::registerAll() has run (or construct
// it directly); exported for pluginlib as slam_plugins/mrpt_icp.
class MrptIcpSlam : public SlamBackendBase {
 public:
  // Keys of the "mrpt_icp" section of a SLAM config, with defaults.
  struct Options {
    // icp_* keys; Levenberg-Marquardt here (MRPT's classic ICP diverged on
    // intel and mit-csail with the points map, see the README).
    MrptIcpOptions icp = [] {
      MrptIcpOptions o;
      o.algorithm = "levenberg_marquardt";
      return o;
    }();
    double min_goodness = 0.6;      // ICP goodness (share of paired points) to accept a match, [0, 1)
    bool match_against_grid = false;  // align to the occupancy grid instead of the points map
    double point_spacing = 0.02;    // m between points kept in the points map (and in scans for ICP)
    double occupancy_certainty = 0.65;  // per-scan occupancy update, in (0.5, 1)
    double range_std = 0.01;        // m, range noise MRPT assumes
    std::string map_export = "probability";  // probability (0..100 / -1) | trinary (0 / 100 / -1)
    bool verbose = false;           // let MRPT print its progress to the console
  };

  struct Stats {
    uint64_t processed = 0;  // processActionObservation calls
    uint64_t inserted = 0;   // observations MRPT inserted into its maps
  };

  MrptIcpSlam();
  ~MrptIcpSlam() override;

  std::string name() const override { return "mrpt_icp"; }
  wheelchair_hw::OccupancyGrid map() const override;

  const Options& backendOptions() const { return icp_options_; }
  Stats stats() const;

  // Reads the "mrpt_icp" keys; throws wheelchair_hw::ConfigError naming the key.
  static Options readOptions(const SlamConfig& config);

 protected:
  void configureBackend(const SlamConfig& config) override;
  wheelchair_hw::Pose2D integrate(const PointCloud& cloud, const wheelchair_hw::Pose2D& predicted,
                                  const wheelchair_hw::Pose2D& odometry) override;
  uint64_t memoryBytes() const override;

 private:
  struct Impl;  // the MRPT objects (keeps MRPT out of this header)
  Options icp_options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slam_plugins
