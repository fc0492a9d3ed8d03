#pragma once

#include <string>
#include <vector>

#include "slam_plugins/ate.h"
#include "slam_plugins/global_error.h"
#include "slam_plugins/relative_error.h"
#include "slam_plugins/trajectory.h"
#include "wheelchair_hw/json_object.h"

namespace slam_plugins {

// One evaluation of PlacementObjective: the value to minimise, its terms and
// the full metrics behind them.
struct ObjectiveResult {
  std::string kind;
  double value = 0.0;  // +inf when !valid
  bool valid = false;
  std::string reason;  // why not valid
  bool align_origin = false;  // the global term was over the origin-aligned estimate

  double relative_term = 0.0;  // ½·Σ trans(δ_ij − δ*_ij) over the relations (m)
  double global_term = 0.0;    // ½·Σ_t |r_true,t − r_slam,t| over the estimated poses (m)
  double coverage = 0.0;       // share of the ground-truth relations that were used

  RelativeErrorResult relative;
  GlobalErrorResult global;
  AteResult ate;

  // {"kind", "value", "valid", "reason", "align_origin", "relative_term_m", "global_term_m", "coverage",
  //  "rpe_trans_mean_m", "rpe_rot_mean_deg", "global_mean_m", "ate_rmse_m",
  //  "ate_rmse_unaligned_m", "relations", "relations_used", "poses_used"}
  wheelchair_hw::JsonObject json() const;
};

// The objective of the placement optimiser, selectable by name (minimised):
//
//  "eq4_11"   the dissertation's eq. 4.11: ½·Σ_relations trans(δ_ij − δ*_ij)
//             + ½·Σ_t |r_true,t − r_slam,t| (m), sums not means; relations
//             from the ground truth every Options::relation_delta_s, the
//             global term over the estimated poses' stamps (GlobalError,
//             with the estimate's start put on the true start by default).
//  "rpe"      the mean translational relative error (m) over those relations.
//  "ate_rmse" ATE RMSE after SE(2) alignment (m).
//  "weighted" w_relative·Σ trans + w_rotation·Σ rot (deg) + w_global·Σ |r|
//             + w_ate·ATE RMSE; the default weights (½, 0, ½, 0) make it eq4_11.
//
// Sums reward a SLAM that outputs fewer poses (a run that dies early sums
// fewer errors). So for every kind a run whose estimate covers fewer than
// Options::min_coverage of the ground-truth relations (or none) is invalid:
// value +inf, with the reason. min_coverage = 0 turns this off.
class PlacementObjective {
 public:
  struct Options {
    std::string kind = "eq4_11";
    double relation_delta_s = 0.5;  // relations every 0.5 s of ground truth
    double tolerance_s = 0.1;       // pose look-up tolerance (relative and global terms)
    double ate_max_diff_s = 0.01;   // ATE association (evo's default)
    double min_coverage = 0.9;
    // GlobalError::Options::align_origin for the global term: the SLAM's map
    // frame starts at its first pose, the ground truth is in the world frame
    // (the identity when the SLAM was started at the true pose).
    bool align_origin = true;
    // The global term's stamps: 0 = every estimated pose (eq. 4.11 as
    // written); > 0 = the estimated poses thinned to one per global_every_s
    // (the first, then each first one at least that long after the last
    // kept). The sum grows with the rate the SLAM outputs poses at (a 100 Hz
    // estimate sums 50 times more terms than a 2 Hz one), so runs compare
    // only at the same rate; global_every_s = relation_delta_s puts the
    // global term on the relations' 0.5 s grid.
    double global_every_s = 0.0;
    double w_relative = 0.5;
    double w_rotation = 0.0;
    double w_global = 0.5;
    double w_ate = 0.0;
  };

  // Throws wheelchair_hw::ConfigError (key "kind") for an unknown kind and
  // (key of the option) for a negative weight or bad spacing/tolerance.
  PlacementObjective() : PlacementObjective(Options()) {}
  explicit PlacementObjective(Options options);

  ObjectiveResult evaluate(const Trajectory& ground_truth, const Trajectory& estimate) const;

  // The kinds above, in that order.
  static const std::vector<std::string>& kinds();

  const Options& options() const { return options_; }

 private:
  Options options_;
};

}  // namespace slam_plugins
