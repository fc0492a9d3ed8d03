#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_nav/costmap.h"

namespace wheelchair_nav {

// The global planner on OMPL: the chair's pose in SE(2) (or Reeds-Shepp /
// Dubins curves), every state checked with the whole footprint on the
// costmap, RRT* / Informed RRT* / PRM* with a time limit, then shortcut and
// smoothed by OMPL's simplifier and resampled. The samples are drawn mostly
// along the grid planner's path, which also rejects unreachable goals at once.
class OmplPlanner {
 public:
  enum class Algorithm { kRrtStar, kInformedRrtStar, kPrmStar };
  enum class Space { kSE2, kReedsShepp, kDubins };

  struct Options {
    // RRT* takes the guided samples throughout (planner_bench: the best share
    // solved); Informed RRT* needs a metric space: on Reeds-Shepp and Dubins it
    // runs as RRT*.
    Algorithm algorithm = Algorithm::kRrtStar;
    Space space = Space::kSE2;
    double turning_radius = 0.6;  // m, Reeds-Shepp and Dubins
    double time_limit_s = 0.5;    // the whole plan() call, simplification included
    // After the first solution, keep improving it this long (within the limit).
    double refine_time_s = 0.05;
    double range_m = 1.5;  // the tree's step; 0: OMPL's default (a fifth of the extent)
    // Share of the samples drawn near the grid planner's path (0 = uniform
    // sampling, and no grid plan first), and their spread. Informed RRT*
    // samples its informed set itself once it has a solution.
    double guide_bias = 0.7;
    double guide_sigma_m = 0.4;
    // States whose centre cell is unknown: allowed (exploration goals lie at
    // the edge of the known map) or not.
    bool allow_unknown = true;
    // A state is valid while its footprint touches no lethal cell; this adds a
    // clearance: centre cells of this cost or more are invalid too (0 = off).
    int centre_cost_limit = 0;
    // A start in collision is replaced by the nearest valid pose this close (m).
    double start_escape_m = 0.3;
    bool simplify = true;
    double waypoint_spacing_m = 0.05;  // of the returned path
    // Rotation weight of SE(2) distances (m per rad): turning on the spot counts.
    double rotation_weight_m = 0.3;
    // When the search runs out of time: the grid planner's path instead, with
    // the chair facing along it, if every motion along it (turns included) is
    // collision-free for the footprint. Checked before the search, within the
    // time limit. Narrow doors are where OMPL runs out of time.
    bool guide_fallback = true;
    // On SE(2): the solution as the chair drives it (straight runs facing
    // along, turns on the spot at the simplified path's vertices) when all of
    // that is clear (Result::drivable); else the SE(2) path as it is, whose
    // poses may turn while moving sideways.
    bool drivable = true;
    double spot_turn_rad = 0.2;  // smaller turns at vertices are left to the controller
  };

  struct Result {
    bool ok = false;
    std::string reason;  // why not, when !ok
    std::vector<wheelchair_hw::Pose2D> path;  // map frame, start to goal
    double length_m = 0.0;
    double time_s = 0.0;           // wall time of plan()
    double first_solution_s = -1;  // when the planner first had a solution
    bool timed_out = false;   // the search found no path within the time limit
    bool from_guide = false;  // ok with the checked grid path (guide_fallback)
    bool drivable = false;    // ok with straight runs and turns on the spot (Options::drivable)
  };

  // Throws std::invalid_argument naming a bad option.
  OmplPlanner() : OmplPlanner(Options()) {}
  explicit OmplPlanner(Options options);

  // Never throws for bad poses: they give !ok with a reason.
  Result plan(const Costmap& costmap, const wheelchair_hw::Pose2D& start, const wheelchair_hw::Pose2D& goal) const;

  const Options& options() const { return options_; }
  // "rrt_star", "informed_rrt_star", "prm_star" / "se2", "reeds_shepp", "dubins";
  // throw std::invalid_argument for other names.
  static Algorithm algorithmByName(const std::string& name);
  static Space spaceByName(const std::string& name);

 private:
  Options options_;
};

}  // namespace wheelchair_nav
