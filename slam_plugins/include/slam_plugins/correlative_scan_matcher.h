#pragma once

#include <vector>

#include "slam_plugins/distance_field.h"
#include "wheelchair_hw/polygon.h"
#include "wheelchair_hw/pose2d.h"

namespace slam_plugins {

// Exhaustive correlative scan matching on a lattice of poses round an
// initial guess (Olson 2009, the brute-force form): every pose of the
// window is scored by the mean of exp(-d² / 2σ²) over the scan's points,
// d the distance field at the point's cell, and the best pose is returned.
// Meant to be coarse and small (a few thousand poses) to pull a poor
// odometry prediction into the basin of a gradient matcher, which then
// refines it.
class CorrelativeScanMatcher {
 public:
  struct Options {
    double linear_window = 0.2;   // m, half-width in x and y
    double angular_window = 0.3;  // rad, half-width
    double linear_step = 0.05;    // m
    double angular_step = 0.01;   // rad
    double sigma = 0.05;          // m
  };

  struct Result {
    wheelchair_hw::Pose2D pose;
    double score = 0.0;  // mean point score of `pose`, in [0, 1]
    int evaluated = 0;   // poses scored
  };

  CorrelativeScanMatcher() : CorrelativeScanMatcher(Options()) {}
  // Throws std::invalid_argument on a non-positive step or sigma.
  explicit CorrelativeScanMatcher(const Options& options);
  const Options& options() const { return options_; }

  // `points` in base_link; `initial` and the result are map poses of base_link.
  Result match(const DistanceField& field, const std::vector<wheelchair_hw::Point2D>& points,
               const wheelchair_hw::Pose2D& initial) const;

 private:
  Options options_;
};

}  // namespace slam_plugins
