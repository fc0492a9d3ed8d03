#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "slam_plugins/likelihood_field_map.h"
#include "slam_plugins/point_cloud.h"
#include "wheelchair_hw/polygon.h"
#include "wheelchair_hw/pose2d.h"

namespace slam_plugins {

// A small local map of a run of consecutive scans (Hess et al. 2016): a
// log-odds grid with its distance field, built in the local-SLAM frame.
// Its anchor is the local pose of the first scan; the pose graph moves the
// submap as one rigid piece through the anchor: a submap whose anchor is at
// global pose S maps grid point p to S ⊕ anchor⁻¹ ⊕ p.
//
// Scans are inserted while the submap is active; finish() freezes it, after
// which it only serves loop closure and the fused map.
class Submap {
 public:
  Submap(const LikelihoodFieldMap::Options& options, const wheelchair_hw::Pose2D& anchor)
      : map_(options), anchor_(anchor) {}

  // Inserts a cloud whose base_link was at `local_pose` (local-SLAM frame).
  void insert(const PointCloud& cloud, const wheelchair_hw::Pose2D& local_pose) {
    map_.insert(cloud, local_pose);
    ++scans_;
    sum_x_ += local_pose.x;
    sum_y_ += local_pose.y;
    origins_.push_back({local_pose.x, local_pose.y});
  }
  void finish() { finished_ = true; }

  bool finished() const { return finished_; }
  int scans() const { return scans_; }
  const wheelchair_hw::Pose2D& anchor() const { return anchor_; }
  // Mean position of the inserted scans, in the local-SLAM frame.
  wheelchair_hw::Point2D centre() const {
    return scans_ > 0 ? wheelchair_hw::Point2D{sum_x_ / scans_, sum_y_ / scans_}
                      : wheelchair_hw::Point2D{anchor_.x, anchor_.y};
  }
  // Distance (m) from a point of the grid frame to the nearest position a
  // scan was inserted from (infinity before the first scan).
  double distanceToScans(const wheelchair_hw::Point2D& p) const {
    double best = std::numeric_limits<double>::infinity();
    for (const wheelchair_hw::Point2D& o : origins_) best = std::min(best, std::hypot(o.x - p.x, o.y - p.y));
    return best;
  }
  // The transform from grid (local-SLAM) coordinates to the frame in which
  // the anchor sits at `anchor_pose`.
  wheelchair_hw::Pose2D gridToFrame(const wheelchair_hw::Pose2D& anchor_pose) const {
    return anchor_pose * anchor_.inverse();
  }

  const LikelihoodFieldMap& map() const { return map_; }
  std::size_t memoryBytes() const {
    return sizeof(*this) + map_.memoryBytes() + origins_.capacity() * sizeof(wheelchair_hw::Point2D);
  }

 private:
  LikelihoodFieldMap map_;
  wheelchair_hw::Pose2D anchor_;
  int scans_ = 0;
  double sum_x_ = 0.0, sum_y_ = 0.0;
  std::vector<wheelchair_hw::Point2D> origins_;  // of the inserted scans, grid frame
  bool finished_ = false;
};

}  // namespace slam_plugins
