#pragma once

#include <cstddef>
#include <vector>

#include "wheelchair_hw/pose2d.h"

namespace slam_plugins {

// A 2D pose graph: nodes are poses (x, y, θ) in one frame, constraints are
// measured relative poses between two nodes,  z ≈ pose(from)⁻¹ ⊕ pose(to),
// with independent standard deviations for the translation (in from's
// frame) and the rotation. Robust constraints (loop closures) have their
// squared error passed through the optimiser's robust loss.
//
// Plain data: PoseGraphOptimizer moves the poses. Node ids are indices.
class PoseGraph {
 public:
  enum class Kind {
    kSequential,   // consecutive scans, from local SLAM
    kIntraSubmap,  // a scan and a submap it was inserted into
    kLoop,         // a scan matched against an older submap
    kOther,
  };

  struct Constraint {
    std::size_t from = 0;
    std::size_t to = 0;
    wheelchair_hw::Pose2D relative;  // pose(from)⁻¹ ⊕ pose(to)
    double sigma_xy = 0.01;          // m
    double sigma_theta = 0.01;       // rad
    bool robust = false;
    Kind kind = Kind::kOther;
  };

  std::size_t addNode(const wheelchair_hw::Pose2D& pose, bool fixed = false) {
    poses_.push_back(pose);
    fixed_.push_back(fixed);
    return poses_.size() - 1;
  }
  void addConstraint(const Constraint& c) { constraints_.push_back(c); }

  std::size_t size() const { return poses_.size(); }
  const wheelchair_hw::Pose2D& pose(std::size_t id) const { return poses_[id]; }
  void setPose(std::size_t id, const wheelchair_hw::Pose2D& pose) { poses_[id] = pose; }
  bool fixed(std::size_t id) const { return fixed_[id]; }
  void setFixed(std::size_t id, bool fixed) { fixed_[id] = fixed; }
  const std::vector<wheelchair_hw::Pose2D>& poses() const { return poses_; }
  const std::vector<Constraint>& constraints() const { return constraints_; }

  // The constraint's residual at the current poses: translation error (m, in
  // from's frame) and rotation error (rad), not scaled by the sigmas.
  wheelchair_hw::Pose2D error(const Constraint& c) const {
    const wheelchair_hw::Pose2D predicted = poses_[c.from].between(poses_[c.to]);
    return {predicted.x - c.relative.x, predicted.y - c.relative.y,
            wheelchair_hw::normalizeAngle(predicted.theta - c.relative.theta)};
  }

  std::size_t memoryBytes() const {
    return poses_.capacity() * sizeof(wheelchair_hw::Pose2D) + fixed_.capacity() / 8 +
           constraints_.capacity() * sizeof(Constraint);
  }

 private:
  std::vector<wheelchair_hw::Pose2D> poses_;
  std::vector<bool> fixed_;
  std::vector<Constraint> constraints_;
};

}  // namespace slam_plugins
