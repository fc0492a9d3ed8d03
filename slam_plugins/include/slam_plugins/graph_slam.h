#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "slam_plugins/branch_and_bound_matcher.h"
#include "slam_plugins/correlative_scan_matcher.h"
#include "slam_plugins/map_matcher_options.h"
#include "slam_plugins/pose_graph.h"
#include "slam_plugins/pose_graph_optimizer.h"
#include "slam_plugins/scan_matcher.h"
#include "slam_plugins/slam_backend_base.h"
#include "slam_plugins/submap.h"

namespace slam_plugins {

// Backend "graph": pose-graph SLAM in the style of Cartographer (Hess et al.
// 2016), Karto and SLAM Toolbox.
//
// Local SLAM: every scan is matched (robust Levenberg-Marquardt on the
// distance field) against the older of the two active submaps, starting
// from the odometry prediction; each integrated scan is inserted into both
// active submaps. A submap takes 2 × submap_scans scans: a new one starts
// when the newest has submap_scans, and the oldest is then finished.
//
// Pose graph: one node per integrated scan and one per submap (its anchor);
// constraints between consecutive scans (local SLAM's relative motion),
// between a scan and the submaps it went into, and loop closures: each new
// scan is searched, by branch and bound over a window round its current
// estimate, in the finished submaps near it; a match scoring at least
// loop_min_score is refined by the scan matcher and added with a robust
// (Huber or Cauchy) loss. Ceres optimises the graph every optimize_every
// scans, and once more before trajectory() or map() are read when anything
// changed since. The local-SLAM frame then follows the newest submap, so the
// online pose jumps with the corrections.
//
// revisedKeyframes() are the optimised scan poses (trajectory() is the
// revised trajectory); map() fuses all submaps at their optimised poses.
class GraphSlam : public SlamBackendBase {
 public:
  // Keys of the "graph" section of a SLAM config, with defaults.
  // The shared keys (MapMatcherOptions: each submap's map, and the local
  // scan matching as the likelihood_field backend's; the distance field
  // reaching 0.5 m here) and these.
  struct Options : MapMatcherOptions {
    Options() { max_distance = 0.5; }
    // Submaps: scans before the next submap starts (each submap gets twice this).
    int submap_scans = 35;

    bool track_scans = true;               // also match the scans between integrations
    double prior_sigma_xy = 0.0;           // m; Gaussian prior towards the prediction, 0: none
    double prior_sigma_theta = 0.0;        // rad
    // A coarse exhaustive search round the prediction before the matcher, for
    // poor odometry: "off", "fallback" (when the match from the prediction
    // has fewer inliers than local_search_trigger) or "always". The better
    // (lower cost) of the two matches is kept.
    std::string local_search = "fallback";
    double local_search_trigger = 0.8;
    double local_search_linear_window = 0.2;   // m, half-width
    double local_search_angular_window = 0.35; // rad, half-width
    double local_search_linear_step = 0.05;    // m
    double local_search_angular_step = 0.01;   // rad
    double local_search_sigma = 0.05;          // m
    double local_search_point_spacing = 0.15;  // m, thinning of the scan for the search
    // Standing still (the odometry shows no motion since the last scan), a
    // match that stays within this of the last pose (m, and rad) is kept
    // without the fallback search: the search's guesses are all the last pose
    // then, and a search per scan of a parked chair found the same pose again
    // and again (15x the cost of a moving chair's scans). 0: search as usual.
    double stationary_tolerance = 0.01;

    // Loop closure.
    bool loop_closure = true;
    double loop_max_distance = 8.0;     // m: submaps with a scan taken nearer than this are searched
    double loop_linear_window = 3.0;    // m, half-width of the search
    double loop_angular_window = 0.5;   // rad, half-width
    double loop_angular_step = 0.0;     // rad; 0: one cell at the scan's reach
    double loop_step_range = 10.0;      // m; points beyond do not shrink the automatic step
    double loop_min_score = 0.6;        // branch-and-bound score to accept, in [0, 1]
    double loop_score_sigma = 0.05;     // m, width of the score around walls
    int loop_levels = 7;                // pyramid levels of the precomputed grids
    double loop_sampling = 0.3;         // share of (scan, submap) pairs searched
    double loop_point_spacing = 0.1;    // m, thinning of the scan for the search
    int loop_max_points = 150;
    double loop_min_inlier_fraction = 0.6;  // after refinement
    double loop_max_refinement = 0.15;  // m the refinement may move the search result
    int loop_grid_cache = 32;           // finished submaps whose search grids are kept (LRU)
    // Loop-closure tracking: after a scan closed against a submap, the next
    // loop_track_nodes scans are searched against it in a small window round
    // the pose that closure and local SLAM's motion since predict (cheap, so
    // every one of them; 0: off).
    int loop_track_nodes = 10;
    double loop_track_linear_window = 0.3;   // m, half-width
    double loop_track_angular_window = 0.1;  // rad, half-width

    // Pose graph: standard deviations of the constraints.
    double sequential_sigma_xy = 0.005;   // m, consecutive scans
    double sequential_sigma_theta = 0.005;// rad
    double submap_sigma_xy = 0.05;        // m, scan to its own submaps
    double submap_sigma_theta = 0.025;    // rad
    double loop_sigma_xy = 0.01;          // m, loop closures
    double loop_sigma_theta = 0.003;      // rad
    std::string loop_loss = "cauchy";     // squared | huber | cauchy
    double loop_loss_scale = 10.0;        // in standard deviations
    int optimize_every = 50;              // integrated scans between optimisations; 0: only at the end
    int optimizer_iterations = 15;
    int final_iterations = 50;
  };

  struct Stats {
    uint64_t matches = 0;
    uint64_t refused = 0;
    uint64_t local_searches = 0;   // correlative searches in local SLAM
    uint64_t local_search_wins = 0;  // ... whose match replaced the one from the prediction
    uint64_t loop_searches = 0;    // (scan, submap) branch-and-bound searches
    uint64_t loop_candidates = 0;  // searches that reached loop_min_score
    uint64_t loop_closures = 0;    // constraints added after refinement
    uint64_t loop_tracked = 0;     // ... of them found by loop-closure tracking
    uint64_t loop_evaluated = 0;   // branch-and-bound candidates scored
    uint64_t optimizations = 0;
    uint64_t grids_built = 0;
    double loop_s = 0.0;           // wall time of loop-closure search
    double optimization_s = 0.0;   // wall time in Ceres
  };

  std::string name() const override { return "graph"; }
  wheelchair_hw::OccupancyGrid map() const override;

  const Options& backendOptions() const { return g_options_; }
  const Stats& stats() const { return stats_; }
  const PoseGraph& graph() const { return graph_; }
  std::size_t submapCount() const { return submaps_.size(); }

  // Runs the final optimisation now if anything changed since the last one
  // (trajectory() and map() do this themselves).
  void finalize() const;

  // Reads the "graph" keys; throws wheelchair_hw::ConfigError naming the key.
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
  struct Node {
    wheelchair_hw::Pose2D local;  // in the local-SLAM frame
    std::size_t vertex = 0;       // in graph_
  };
  struct SubmapSlot {
    std::unique_ptr<Submap> submap;
    std::size_t vertex = 0;       // in graph_
    double sampler = 0.0;         // accumulates loop_sampling per scan considered
    std::size_t closure_node = static_cast<std::size_t>(-1);  // the latest scan closed against it
    wheelchair_hw::Pose2D closure_pose;  // that scan's pose in the grid frame
    std::shared_ptr<const BranchAndBoundMatcher::Grid> grid;  // built on demand, cached
    uint64_t grid_used = 0;
  };

  wheelchair_hw::Pose2D predictLocal(const wheelchair_hw::Pose2D& predicted, const wheelchair_hw::Pose2D& odometry) const;
  // Local SLAM's match of a cloud against the matching submap. When the
  // match from the prediction is poor, correlative searches round the
  // prediction, a constant-velocity guess and the last pose (odometry can
  // stall and then jump) seed further matches; the lowest-cost plausible one wins.
  // standing_still: no odometry motion since the previous scan.
  wheelchair_hw::Pose2D matchLocal(const PointCloud& cloud, const wheelchair_hw::Pose2D& predicted, bool standing_still);
  bool standingStill(const wheelchair_hw::Pose2D& odometry) const;
  // Local SLAM moved on to `local` at `stamp`.
  void advance(const wheelchair_hw::Pose2D& local, const wheelchair_hw::Pose2D& odometry, double stamp);
  void addSubmap(const wheelchair_hw::Pose2D& local_anchor);
  void searchLoops(const PointCloud& cloud, std::size_t node);
  const BranchAndBoundMatcher::Grid& searchGrid(std::size_t submap);
  // Optimises the graph (const: the final optimisation runs from const readers).
  void optimize(int iterations) const;

  Options g_options_;
  LikelihoodFieldMap::Options map_options_;
  ScanMatcher matcher_;
  CorrelativeScanMatcher local_search_;
  BranchAndBoundMatcher loop_matcher_;
  BranchAndBoundMatcher track_matcher_;
  PoseGraphOptimizer optimizer_;

  std::vector<SubmapSlot> submaps_;
  std::vector<std::size_t> active_;  // indices into submaps_, oldest first (at most two)
  std::vector<Node> nodes_;
  mutable PoseGraph graph_;
  // local-SLAM frame -> map frame; follows the newest submap after each optimisation.
  mutable wheelchair_hw::Pose2D local_to_global_;
  mutable bool dirty_ = false;  // the graph changed since the last optimisation
  mutable int since_optimization_ = 0;

  wheelchair_hw::Pose2D last_local_;
  wheelchair_hw::Pose2D last_odometry_;
  double last_stamp_ = 0.0;
  wheelchair_hw::Pose2D last_motion_;  // local motion of the last step
  double last_dt_ = 0.0;               // and its duration
  bool has_motion_ = false;
  bool started_ = false;
  uint64_t grid_clock_ = 0;

  std::vector<wheelchair_hw::Point2D> points_;       // scratch
  std::vector<wheelchair_hw::Point2D> loop_points_;  // scratch
  std::vector<wheelchair_hw::Point2D> search_points_;  // scratch
  mutable Stats stats_;
};

}  // namespace slam_plugins
