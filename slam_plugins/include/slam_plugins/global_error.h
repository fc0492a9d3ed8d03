#pragma once

#include <cstddef>
#include <vector>

#include "slam_plugins/error_stats.h"
#include "slam_plugins/trajectory.h"
#include "wheelchair_hw/json_object.h"

namespace slam_plugins {

// Everything GlobalError computes.
struct GlobalErrorResult {
  std::size_t estimated = 0;  // estimated poses given
  std::size_t used = 0;       // with a ground-truth pose in time
  std::size_t skipped = 0;    // without: estimated = used + skipped

  ErrorStats x;          // |x_gt − x_est| (m)
  ErrorStats y;          // |y_gt − y_est| (m)
  ErrorStats euclidean;  // |r_gt − r_est| (m); eq. 4.11's global term is ½·euclidean.sum
  // With Options::align_origin: T applied to the estimate (identity otherwise).
  wheelchair_hw::Pose2D origin_alignment;

  // {"estimated", "used", "skipped", "x_m": {...}, "y_m": {...}, "euclidean_m": {...}}
  wheelchair_hw::JsonObject json() const;
};

// The dissertation's global position error (eqs. 4.9-4.10, Tables 5.2 and
// 5.4): for every estimated pose, the ground-truth pose at its stamp, and the
// absolute position error per axis and as a distance. By default the SLAM map
// frame is taken to be the ground truth's frame, as in the dissertation.
//
// Which stamps: the estimated poses' (each SLAM output is scored once; the
// ground truth is the denser one, 100 Hz in the simulator, so a pose is there
// for every SLAM stamp). The ground-truth pose is the nearest in time within
// Options::tolerance_s, or, with Options::interpolate, interpolated between
// its two neighbours (when they are at most tolerance_s apart). Estimated
// poses with no ground truth are skipped and counted. No alignment unless
// Options::align_origin.
class GlobalError {
 public:
  struct Options {
    double tolerance_s = 0.1;
    bool interpolate = false;
    // Map the estimate by the T that puts its first pose (the first one with
    // a ground-truth pose) onto the ground-truth pose at that stamp, like
    // evo's --align_origin: for a SLAM whose map frame starts at its first
    // pose while the ground truth is in the world frame. The identity when
    // the SLAM was started at the true pose.
    bool align_origin = false;
  };

  GlobalError() : GlobalError(Options()) {}
  explicit GlobalError(Options options) : options_(options) {}

  GlobalErrorResult evaluate(const Trajectory& ground_truth, const Trajectory& estimate) const;

 private:
  Options options_;
};

}  // namespace slam_plugins
