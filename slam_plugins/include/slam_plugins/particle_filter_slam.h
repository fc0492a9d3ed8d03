#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "slam_plugins/likelihood_field_map.h"
#include "slam_plugins/map_matcher_options.h"
#include "slam_plugins/particle.h"
#include "slam_plugins/scan_matcher.h"
#include "slam_plugins/slam_backend_base.h"
#include "slam_plugins/worker_pool.h"

namespace slam_plugins {

// Backend "particle_filter": a Rao-Blackwellised particle filter in the
// style of GMapping (Grisetti et al. 2007) and LaMa's PF SLAM (Pedrosa et al.
// 2017). Each particle carries a pose, a path and its own map (log-odds
// occupancy plus an incrementally updated distance field). At every
// integration each particle
//   1. draws its motion from the odometry increment with noise growing with
//      the distance and the angle travelled,
//   2. refines the drawn pose by matching the scan against its own map
//      (robust Levenberg-Marquardt on the distance field): the scan-matched
//      proposal; a poor match keeps the drawn pose. With track_scans the
//      match has a second start: the same draw applied to the tracked
//      increment (the scans between integrations matched one by one), and
//      whichever start fits the particle's map better is refined. Odometry
//      that is off by more than the matcher's basin over one integration
//      (the simulator's 25 % scale error: 0.17 m and 0.08 rad per update)
//      then still gets matched instead of leaving the particles scattered,
//   3. multiplies its weight by the likelihood of the scan at that pose;
// then the filter resamples (systematic, low variance) only when the
// effective sample size Neff = 1 / Σ w² falls below resample_threshold × N,
// and every distinct particle inserts the scan into its map. Copies made by
// resampling share their parent's map tiles and path nodes; copies of one
// parent insert the scan once and share the result.
//
// Particles are processed by SlamOptions::threads threads. Every random
// number a particle draws comes from a stream keyed by (SlamOptions::seed,
// update, particle), and everything else is computed in a fixed order, so
// the result does not depend on the thread count.
//
// pose() and map() are the best particle's (highest weight), and
// trajectory() is the best particle's path.
class ParticleFilterSlam : public SlamBackendBase {
 public:
  // Keys of the "particle_filter" section of a SLAM config, with defaults.
  // The shared keys (MapMatcherOptions) and these. Every particle's map and
  // the matcher of the proposal use the shared ones; different defaults:
  // beams without a return clear 8 m, the field reaches 0.5 m, 15 matcher
  // iterations. A refused match keeps the particle at its drawn pose.
  struct Options : MapMatcherOptions {
    Options() {
      max_free_range = 8.0;
      max_distance = 0.5;
      max_iterations = 15;
    }
    // A Gaussian prior of the matches towards their start (the drawn pose;
    // the odometry prediction when tracking), m and rad; 0: none. It only
    // matters where the scan leaves a direction free (a corridor), since it
    // is weighed as one point of noise loss_scale against every matched point:
    // information loss_scale² / sigma².
    double prior_sigma_xy = 0.0;
    double prior_sigma_theta = 0.0;
    // Motion model: the standard deviation of the noise added to the
    // odometry increment, per m travelled and per rad turned.
    double sigma_xy_per_m = 0.1;       // m / m
    double sigma_xy_per_rad = 0.05;    // m / rad
    double sigma_theta_per_m = 0.05;   // rad / m
    double sigma_theta_per_rad = 0.1;  // rad / rad
    // How a particle's new pose is drawn:
    //  "sample_then_match": draw the motion from the noisy odometry, then
    //    match from the drawn pose (LaMa PF): noise that the scan pins down
    //    is matched away, and different draws can fall into different basins;
    //  "match_then_sample": match from the odometry prediction, then draw from
    //    the product of the motion Gaussian and the match's Gaussian (its
    //    covariance times proposal_scale²), the Gaussian approximation of the
    //    optimal proposal (GMapping): copies of one parent match once.
    std::string proposal = "sample_then_match";
    double proposal_scale = 1.0;
    // Observation likelihood: log w += -Σ ρ(d_i) / (2 loss_scale²) × likelihood_beams / n,
    // ρ the robust loss of each of the n matched points' distance to the map:
    // the scan counts as likelihood_beams independent beams (beams of one
    // scan are far from independent; fewer makes the weights flatter).
    double likelihood_beams = 1.0;
    // Resample when Neff < resample_threshold × particles (0: never, 1: every update).
    double resample_threshold = 0.5;
    // Match every scan between integrations against the best particle's
    // map (false: odometry alone there); their increment since the last
    // integration is the second start of every particle's match.
    bool track_scans = true;
    // The two starts are scored on a subset of the points; each scoring
    // within refine_ratio of the better is refined, and the tracked one is
    // kept only when it ends with a cost tracked_margin below odometry's:
    // where the map cannot tell them apart (a corridor), odometry wins,
    // since the tracker can slide there.
    double tracked_margin = 0.05;
    double refine_ratio = 1.3;
  };

  // What the last integration did.
  struct UpdateInfo {
    uint64_t update = 0;     // integrations so far, the first scan included
    double neff = 0.0;       // effective sample size before resampling
    bool resampled = false;
    std::size_t inserted = 0;  // distinct maps the scan was inserted into
    std::size_t best = 0;      // index of the best particle afterwards
    int refused = 0;           // particles whose match was refused
  };

  struct Stats {
    uint64_t updates = 0;
    uint64_t resamplings = 0;
    uint64_t matches = 0;            // proposals: one per particle and integration
    uint64_t match_iterations = 0;   // of the proposals' matches
    uint64_t refused = 0;            // proposals that kept the drawn pose
    uint64_t inserts = 0;     // map inserts (copies of one parent insert once)
    uint64_t cell_flips = 0;  // cells whose occupied state an insert flipped (distance field work)
  };

  ParticleFilterSlam();
  ~ParticleFilterSlam() override;

  std::string name() const override { return "particle_filter"; }
  wheelchair_hw::OccupancyGrid map() const override;

  const Options& backendOptions() const { return pf_options_; }
  const std::vector<Particle>& particles() const { return particles_; }
  std::size_t bestIndex() const { return best_; }
  const UpdateInfo& lastUpdate() const { return last_update_; }
  const Stats& stats() const { return stats_; }

  // Reads the "particle_filter" keys; throws wheelchair_hw::ConfigError naming the key.
  static Options readOptions(const SlamConfig& config);

 protected:
  void configureBackend(const SlamConfig& config) override;
  wheelchair_hw::Pose2D integrate(const PointCloud& cloud, const wheelchair_hw::Pose2D& predicted,
                                  const wheelchair_hw::Pose2D& odometry) override;
  wheelchair_hw::Pose2D track(const PointCloud& cloud, const wheelchair_hw::Pose2D& predicted,
                              const wheelchair_hw::Pose2D& odometry) override;
  std::vector<wheelchair_hw::Pose2D> revisedKeyframes() const override;
  uint64_t memoryBytes() const override;

 private:
  struct Proposal {
    bool refused = false;
    int iterations = 0;
    // match_then_sample: the match, and the Gaussian to draw from.
    wheelchair_hw::Pose2D mode;
    double log_likelihood = 0.0;
    wheelchair_hw::Pose2D mean;
    Eigen::Matrix3d sqrt_covariance = Eigen::Matrix3d::Zero();  // lower Cholesky factor
  };
  struct MotionNoise {
    double sigma_xy = 0.0;     // m, on x and y of the increment
    double sigma_theta = 0.0;  // rad
  };

  void start(const PointCloud& cloud, const wheelchair_hw::Pose2D& pose);
  MotionNoise motionNoise(const wheelchair_hw::Pose2D& delta) const;
  double logLikelihood(const ScanMatcher::Result& m) const;
  // Matches points_ to `map` from the better fitting of `start` and
  // `second` (ScanMatcher's multi-start; only `start` when has_second is
  // false), with the prior towards `start` when configured. `from` is the
  // start refined; a refused match is the evaluation there.
  ScanMatcher::Result matchFrom(const LikelihoodFieldMap& map, const wheelchair_hw::Pose2D& start, bool has_second,
                                const wheelchair_hw::Pose2D& second, bool& refused,
                                wheelchair_hw::Pose2D& from) const;
  // sample_then_match: draws, matches and weighs particle i (safe to run for
  // distinct i in parallel).
  void sampleThenMatch(std::size_t i, const wheelchair_hw::Pose2D& delta, Proposal& out);
  // match_then_sample: the match and proposal of particle `first` (and its
  // identical copies), then one particle's draw from it.
  void matchMode(std::size_t first, const wheelchair_hw::Pose2D& delta, Proposal& out) const;
  void sampleFromMode(std::size_t i, const Proposal& mode);
  double normalizeWeights();  // returns Neff
  void resample();
  void insertScan(const PointCloud& cloud);
  // The prior towards `pose` (information zero when there is none).
  ScanMatcher::Prior priorAt(const wheelchair_hw::Pose2D& pose) const;
  bool matchAcceptable(const ScanMatcher::Result& r, const wheelchair_hw::Pose2D& from) const;

  Options pf_options_;
  LikelihoodFieldMap::Options map_options_;
  ScanMatcher matcher_;
  std::unique_ptr<WorkerPool> pool_;
  std::vector<Particle> particles_;
  // After resampling: the particles that are copies of one parent (same pose,
  // same map), as [first, end) ranges of particles_; else one per particle.
  std::vector<std::size_t> group_starts_;
  // The same for the particles as they are now (set by the insert, valid
  // until the next update moves them); empty: all distinct.
  std::vector<std::size_t> identical_starts_;
  std::size_t best_ = 0;
  uint64_t seed_ = 1;
  wheelchair_hw::Pose2D last_odometry_;  // at the last integration
  wheelchair_hw::Pose2D last_estimate_;  // the pose the last integration returned
  // This update's tracked increment (last_estimate_ to the tracked
  // prediction), the matches' second start when has_tracked_.
  wheelchair_hw::Pose2D tracked_delta_;
  bool has_tracked_ = false;
  std::vector<wheelchair_hw::Point2D> points_;  // the matched returns of the current cloud
  std::vector<Proposal> proposals_;
  std::vector<std::size_t> flips_;  // per insert group, scratch
  UpdateInfo last_update_;
  Stats stats_;
};

}  // namespace slam_plugins
