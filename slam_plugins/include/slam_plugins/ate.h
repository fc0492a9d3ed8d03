#pragma once

#include <cstddef>
#include <vector>

#include "slam_plugins/error_stats.h"
#include "slam_plugins/trajectory.h"
#include "wheelchair_hw/json_object.h"
#include "wheelchair_hw/pose2d.h"

namespace slam_plugins {

// Everything AbsoluteTrajectoryError computes.
struct AteResult {
  std::size_t ground_truth = 0;  // poses given
  std::size_t estimated = 0;
  std::size_t pairs = 0;  // associated pairs the errors are over

  ErrorStats unaligned;  // |p_est − p_gt| (m), positions as they are
  ErrorStats aligned;    // |T·p_est − p_gt| (m) after the SE(2) alignment T
  // T: maps estimate coordinates into ground-truth coordinates.
  wheelchair_hw::Pose2D alignment;
  // Fewer than two distinct estimated positions: T then has no rotation,
  // only the mean offset.
  bool alignment_degenerate = false;

  // {"ground_truth", "estimated", "pairs", "unaligned_m": {...}, "aligned_m": {...},
  //  "alignment": [x, y, theta], "alignment_degenerate"}
  wheelchair_hw::JsonObject json() const;
};

// Absolute trajectory error of the position (Sturm et al. 2012's ATE; evo's
// APE w.r.t. translation_part), with and without rigid SE(2) alignment.
//
// Association as evo's (Trajectory::associate, max_diff 0.01 s by default).
// Alignment: the rotation and translation (no scale) that minimise the sum
// of squared distances between aligned estimated and ground-truth positions
// over the pairs, in closed form (Umeyama 1991 / Horn in 2D: the rotation
// angle is atan2 of the summed cross and dot products of the centred
// positions). For planar trajectories it equals evo's SE(3) Umeyama
// alignment (`evo_ape -a`).
class AbsoluteTrajectoryError {
 public:
  struct Options {
    double max_diff_s = 0.01;  // evo's --t_max_diff default
  };

  AbsoluteTrajectoryError() : AbsoluteTrajectoryError(Options()) {}
  explicit AbsoluteTrajectoryError(Options options) : options_(options) {}

  AteResult evaluate(const Trajectory& ground_truth, const Trajectory& estimate) const;

  // The least-squares T with T·from[i] ≈ to[i] (x, y of the poses; theta is
  // ignored). `degenerate` (if given) tells whether `from` had fewer than two
  // distinct points. from.size() must equal to.size().
  static wheelchair_hw::Pose2D alignSe2(const std::vector<wheelchair_hw::Pose2D>& from,
                                        const std::vector<wheelchair_hw::Pose2D>& to, bool* degenerate = nullptr);

 private:
  Options options_;
};

}  // namespace slam_plugins
