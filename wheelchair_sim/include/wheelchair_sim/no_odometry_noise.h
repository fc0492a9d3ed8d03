#pragma once

#include "wheelchair_sim/odometry_noise.h"

namespace wheelchair_sim {

// Perfect odometry: reports the true increment.
class NoOdometryNoise : public OdometryNoise {
 public:
  std::string name() const override { return "none"; }
  wheelchair_hw::Pose2D apply(const wheelchair_hw::Pose2D& increment, Random&) const override {
    return increment;
  }
};

}  // namespace wheelchair_sim
