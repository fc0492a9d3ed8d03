#pragma once

#include <string>
#include <vector>

#include "slam_plugins/likelihood_field_map.h"
#include "slam_plugins/map_matcher_options.h"
#include "slam_plugins/scan_matcher.h"
#include "slam_plugins/slam_backend_base.h"

namespace slam_plugins {

// Backend "likelihood_field": online SLAM in the style of LaMa's Slam2D and
// Hector SLAM. One log-odds map with an incrementally updated distance
// field; every integration matches the cloud to the map (robust
// Levenberg-Marquardt on the interpolated distance) and inserts it at the
// matched pose; between integrations each scan is matched without changing
// the map (track_scans), so that every scan stamp gets a matched pose.
// Without odometry (SlamOptions::use_odometry = false) each scan is matched
// from a constant-velocity prediction and from the previous estimate,
// Hector-like.
//
// A match is refused (the prediction is kept) when too few points land on
// the map or the correction is implausibly large; refusals are counted.
class LikelihoodFieldSlam : public SlamBackendBase {
 public:
  // Keys of the "likelihood_field" section of a SLAM config, with defaults.
  // The shared keys (MapMatcherOptions, with its defaults) and these.
  struct Options : MapMatcherOptions {
    // An obstacle of the distance field goes only when its log-odds fall
    // below this (hysteresis; equal to occupied_threshold: none).
    double free_threshold = 0.0;
    // A match has converged when a step moves less than these (m, rad).
    double translation_tolerance = 1e-3;
    double rotation_tolerance = 1e-3;
    // Headings tried around the prediction before refining (rad; 0: none),
    // and their spacing (ScanMatcher::Options::rotation_search).
    double rotation_search = 0.4;
    double rotation_search_step = 0.025;
    // Skip the search when the prediction already fits (ScanMatcher::Options::search_skip_score).
    double search_skip_score = 0.3;
    // A second start from a constant-velocity prediction (the matched
    // motion of the last 0.1-1 s extrapolated) catches odometry that stalls
    // and then jumps, or jitters:
    //   "fallback": only when the odometry match's inlier share drops more
    //               than velocity_fallback_drop below its running average,
    //               keeping whichever of the two ends with the lower cost;
    //   "always":   both starts every time, the velocity one preferred only
    //               when it ends constant_velocity_margin better (both are
    //               refined when they score within refine_ratio);
    //   "off".
    // Without odometry (fallback or always) the constant-velocity prediction
    // is the first start and standing still the second.
    std::string constant_velocity = "fallback";
    double velocity_fallback_drop = 0.1;
    double constant_velocity_margin = 0.05;
    double refine_ratio = 1.3;
    // Match every scan between integrations (false: odometry alone there).
    bool track_scans = true;
    // A Gaussian prior towards the odometry prediction (motion model), so
    // that a match cannot slide along a featureless corridor: its standard
    // deviation grows with the odometry motion since the previous estimate,
    //   σ_xy = odometry_sigma_xy + odometry_sigma_xy_per_m · |Δxy|
    //   σ_θ  = odometry_sigma_theta + odometry_sigma_theta_per_rad · |Δθ|
    // and it weighs against the points as if each had the noise loss_scale.
    // A base sigma of 0 switches that part off; no prior without odometry.
    double odometry_sigma_xy = 0.0;
    double odometry_sigma_xy_per_m = 0.2;
    double odometry_sigma_theta = 0.0;
    double odometry_sigma_theta_per_rad = 0.2;
  };

  // Match statistics since configure().
  struct Stats {
    uint64_t matches = 0;
    uint64_t refused = 0;
    uint64_t iterations = 0;
    uint64_t velocity_fallbacks = 0;  // matches that also tried the constant-velocity start
    uint64_t cell_changes = 0;  // cells whose occupied state flipped (distance field updates)
  };

  std::string name() const override { return "likelihood_field"; }
  wheelchair_hw::OccupancyGrid map() const override;

  const Options& backendOptions() const { return lf_options_; }
  const LikelihoodFieldMap& likelihoodMap() const { return map_; }
  const Stats& stats() const { return stats_; }
  const ScanMatcher::Result& lastMatch() const { return last_match_; }
  // LikelihoodFieldMap::conflictFraction of the last integrated cloud at its pose.
  double lastConflict() const { return last_conflict_; }

  // Reads the "likelihood_field" keys; throws wheelchair_hw::ConfigError naming the key.
  static Options readOptions(const SlamConfig& config);

 protected:
  void configureBackend(const SlamConfig& config) override;
  wheelchair_hw::Pose2D integrate(const PointCloud& cloud, const wheelchair_hw::Pose2D& predicted,
                                  const wheelchair_hw::Pose2D& odometry) override;
  wheelchair_hw::Pose2D track(const PointCloud& cloud, const wheelchair_hw::Pose2D& predicted,
                              const wheelchair_hw::Pose2D& odometry) override;
  uint64_t memoryBytes() const override;

 private:
  wheelchair_hw::Pose2D matchCloud(const PointCloud& cloud, const wheelchair_hw::Pose2D& predicted);
  // Records an estimate for the constant-velocity prediction.
  void remember(double stamp, const wheelchair_hw::Pose2D& pose);
  bool velocityPrediction(double stamp, wheelchair_hw::Pose2D& out) const;

  Options lf_options_;
  LikelihoodFieldMap map_;
  ScanMatcher matcher_;
  std::vector<wheelchair_hw::Point2D> points_;  // scratch
  ScanMatcher::Result last_match_;
  double last_conflict_ = 0.0;
  Stats stats_;
  struct Recent {
    double stamp;
    wheelchair_hw::Pose2D pose;
  };
  std::vector<Recent> recent_;  // the last few estimates, oldest first
  std::vector<wheelchair_hw::Pose2D> starts_;  // scratch
  double inlier_average_ = -1.0;  // running average of accepted matches' inlier share
};

}  // namespace slam_plugins
