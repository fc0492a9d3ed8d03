#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "slam_plugins/mrpt_icp_options.h"
#include "slam_plugins/slam_backend_base.h"

namespace slam_plugins {

// Backend "mrpt_rbpf" (library slam_mrpt): a thin wrapper of MRPT 2's
// mrpt::slam::CMetricMapBuilderRBPF, a Rao-Blackwellised particle filter
// with one occupancy grid per particle (SlamOptions::particles of them;
// SlamOptions::seed seeds MRPT's global random generator at configure()).
// Every integration (the base's motion gate) is one particle-filter step
// and, when map_insertion_distance and _angle are 0, one map update: MRPT's
// own insertion and localisation distances are then bypassed
// (debugForceInsertion), so it drops nothing the gate chose. By default the
// map updates are spaced out (2 m or 30 deg), the filter steps are not.
//
// Proposals (key "proposal"):
//   icp      MRPT's pfOptimalProposal: ICP of the scan against each
//            particle's points map (or grid, icp_map), then a sample from the
//            ICP's Gaussian (Grisetti et al.'s improved proposal, approximated);
//   optimal  MRPT's pfAuxiliaryPFOptimal: Blanco et al.'s optimal sampling
//            from the motion model, weighted by the grid's likelihood field;
//   standard MRPT's pfStandardProposal: motion-model samples.
// Weights come from the grid's likelihood field (Thrun's), lf_* keys.
//
// pose() is the weighted mean of the particles (getCurrentPoseEstimation);
// trajectory() hangs every scan off the path of the most likely particle
// (revisedKeyframes). MRPT's random generator is process-global: two
// mrpt_rbpf backends in one process share (and perturb) it.
//
// Needs odometry (use_odometry: false is a configuration error). Not created
// by BackendRegistry until MrptBackends::registerAll() has run (or construct
// it directly); exported for pluginlib as slam_plugins/mrpt_rbpf.
class MrptRbpfSlam : public SlamBackendBase {
 public:
  // Keys of the "mrpt_rbpf" section of a SLAM config, with defaults.
  struct Options {
    std::string proposal = "icp";         // icp | optimal | standard (see above)
    std::string resampling = "multinomial";  // multinomial | residual | stratified | systematic
    double resampling_threshold = 0.5;    // resample when the effective sample size / N drops below (BETA)
    int optimal_max_samples = 100;        // optimal: candidate samples per particle at most
    double pow_factor = 1.0;              // exponent on the observation likelihood, (0, 1]
    double max_loglikelihood_range = 15.0;  // log-weights are clipped to this range below the best
    double icp_min_quality = 0.8;         // icp: ICP goodness MRPT treats as a good match (ICPGlobalAlign_MinQuality)
    std::string icp_map = "points";       // icp: align to a points map each particle keeps (points), or to its grid
    double point_spacing = 0.02;          // icp_map points: m between the points a scan adds to that map
    // icp_* keys, for the icp proposal. The defaults here, with icp_map points,
    // resampling multinomial, icp_min_quality 0.8 and the map updates spaced
    // out (below), are the settings of MRPT's own example for the Intel lab
    // (gridmapping_RBPF_ICPbased_intel.ini): with them the filter holds on the
    // Freiburg datasets, where with ICP against the grid and a map update at
    // every integration it lost track on Intel (docs/slam_results.md).
    MrptIcpOptions icp = [] {
      MrptIcpOptions o;
      o.algorithm = "levenberg_marquardt";
      o.max_iterations = 60;
      o.threshold_dist = 1.0;
      o.threshold_ang = 0.087;
      o.alfa = 0.5;
      o.smallest_threshold_dist = 0.1;
      return o;
    }();
    // MRPT's Gaussian odometry model (CActionRobotMovement2D, mmGaussian) for
    // a step of |d| m and |a| rad: std of x and y = min_std_xy + a1 |d| + a2 |a|,
    // std of heading = min_std_phi + a3 |d| + a4 |a| (m, rad).
    double motion_a1 = 0.1;
    double motion_a2 = 0.05;
    double motion_a3 = 0.02;
    double motion_a4 = 0.1;
    double motion_min_std_xy = 0.02;      // m
    double motion_min_std_phi = 0.0175;   // rad (1 deg)
    // Thrun's likelihood field on each particle's grid.
    double lf_sigma = 0.2;                // m, std of a return's distance to the nearest wall
    int lf_decimation = 5;                // one return in N is scored
    double lf_max_distance = 0.3;         // m, search radius for the nearest wall
    double lf_z_hit = 0.95;
    double lf_z_random = 0.05;
    bool lf_cache = false;                // cache the field per cell (MRPT's enableLikelihoodCache): a double per cell per particle
    double occupancy_certainty = 0.65;    // per-scan occupancy update, in (0.5, 1)
    double range_std = 0.01;              // m, range noise MRPT assumes
    std::string map_export = "probability";  // probability (0..100 / -1) | trinary (0 / 100 / -1)
    // The particles' maps take a scan only after this much motion since their
    // last update (MRPT's insertionLin/AngDistance); the filter still steps on
    // every integration. Both 0: every integration updates the maps.
    double map_insertion_distance = 2.0;  // m
    double map_insertion_angle = 0.52;    // rad (30 deg)
    bool verbose = false;                 // let MRPT print its progress to the console
  };

  struct Stats {
    uint64_t steps = 0;        // particle-filter steps (= integrations)
    uint64_t map_updates = 0;  // of those, the ones that also updated the maps (the first cloud included)
  };

  MrptRbpfSlam();
  ~MrptRbpfSlam() override;

  std::string name() const override { return "mrpt_rbpf"; }
  // The most likely particle's grid.
  wheelchair_hw::OccupancyGrid map() const override;

  const Options& backendOptions() const { return rbpf_options_; }
  Stats stats() const;
  // The particles' current poses and normalised weights.
  std::vector<std::pair<wheelchair_hw::Pose2D, double>> particles() const;

  // Reads the "mrpt_rbpf" keys; throws wheelchair_hw::ConfigError naming the key.
  static Options readOptions(const SlamConfig& config);

 protected:
  void configureBackend(const SlamConfig& config) override;
  wheelchair_hw::Pose2D integrate(const PointCloud& cloud, const wheelchair_hw::Pose2D& predicted,
                                  const wheelchair_hw::Pose2D& odometry) override;
  // The most likely particle's path, one pose per integration.
  std::vector<wheelchair_hw::Pose2D> revisedKeyframes() const override;
  uint64_t memoryBytes() const override;

 private:
  struct Impl;  // the MRPT objects (keeps MRPT out of this header)
  Options rbpf_options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slam_plugins
