#pragma once

#include "wheelchair_sim/odometry_noise.h"

namespace wheelchair_sim {

// The standard odometry motion model (Thrun, Burgard, Fox, Probabilistic
// Robotics, sample_motion_model_odometry): the increment as rotate-translate-
// rotate, each part perturbed with variance
//   rot1:  α1 rot1² + α2 trans²
//   trans: α3 trans² + α4 (rot1² + rot2²)
//   rot2:  α1 rot2² + α2 trans²
// Backward motion is modelled as a negative translation.
class ProbabilisticOdometryNoise : public OdometryNoise {
 public:
  struct Options {
    double alpha1 = 0.2;
    double alpha2 = 0.2;
    double alpha3 = 0.2;
    double alpha4 = 0.2;
  };
  ProbabilisticOdometryNoise() = default;
  explicit ProbabilisticOdometryNoise(const Options& options) : options_(options) {}

  std::string name() const override { return "probabilistic"; }
  wheelchair_hw::Pose2D apply(const wheelchair_hw::Pose2D& increment, Random& random) const override;

 private:
  Options options_;
};

}  // namespace wheelchair_sim
