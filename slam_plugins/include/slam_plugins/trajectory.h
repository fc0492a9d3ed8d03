#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wheelchair_hw/stamped_pose.h"

namespace slam_plugins {

// A trajectory: poses sorted by stamp, looked up by time with binary search.
//
// Input whose stamps go backwards is sorted (stably: poses with equal stamps
// keep their input order) and the number of backward steps is kept in
// backwardSteps(), so a caller can report it; a SLAM log written by several
// threads may come out of order, which is no reason to refuse it. Non-finite
// stamps or poses throw std::invalid_argument.
class Trajectory {
 public:
  // An (index into the first trajectory, index into the second) pair.
  using IndexPair = std::pair<std::size_t, std::size_t>;

  Trajectory() = default;
  explicit Trajectory(std::vector<wheelchair_hw::StampedPose> poses);
  // wheelchair_hw::TumFile::read (ConfigError on bad lines), then as above.
  static Trajectory fromTumFile(const std::string& path);

  const std::vector<wheelchair_hw::StampedPose>& poses() const { return poses_; }
  const wheelchair_hw::StampedPose& operator[](std::size_t i) const { return poses_[i]; }
  std::size_t size() const { return poses_.size(); }
  bool empty() const { return poses_.empty(); }
  // How many times a stamp in the input was smaller than the one before it.
  std::size_t backwardSteps() const { return backward_steps_; }

  // The index of the pose nearest in time to `stamp` if it is within
  // `tolerance` (inclusive); of two equally near, the earlier; of poses with
  // the same stamp, the last one at or before `stamp` or the first one after
  // it. This is evo's nearest-time rule (sync.matching_time_indices).
  std::optional<std::size_t> nearestIndex(double stamp, double tolerance = 0.1) const;
  const wheelchair_hw::StampedPose* nearest(double stamp, double tolerance = 0.1) const;

  // The pose at `stamp`, linear in x and y and along the shorter arc in
  // theta between the two poses around it; nullopt outside the trajectory
  // (no extrapolation) or when those two are more than `max_gap` apart.
  std::optional<wheelchair_hw::Pose2D> interpolate(double stamp, double max_gap = 0.1) const;

  // Pairs of poses at (nearly) the same time, as evo associates two
  // trajectories (sync.associate_trajectories, nearest_time): every pose of
  // the trajectory with fewer poses (`b` on a tie) is matched to its nearest
  // in the other within `max_diff`; unmatched ones are left out. The pairs
  // are (index in a, index in b), in time order; a pose of the longer one may
  // appear in more than one pair.
  static std::vector<IndexPair> associate(const Trajectory& a, const Trajectory& b, double max_diff = 0.01);

 private:
  std::vector<wheelchair_hw::StampedPose> poses_;
  std::size_t backward_steps_ = 0;
};

}  // namespace slam_plugins
