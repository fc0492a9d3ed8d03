#pragma once

#include <memory>
#include <string>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_sim/random.h"

namespace wheelchair_sim {

// Turns each true motion increment (dx, dy, dtheta in the previous pose's
// frame, one per 100 Hz tick) into the increment the odometry reports.
class OdometryNoise {
 public:
  virtual ~OdometryNoise() = default;
  virtual std::string name() const = 0;
  virtual wheelchair_hw::Pose2D apply(const wheelchair_hw::Pose2D& increment, Random& random) const = 0;

  // "thesis", "probabilistic" or "none" with default parameters; throws
  // std::invalid_argument naming the choices otherwise.
  static std::unique_ptr<OdometryNoise> create(const std::string& name);
};

}  // namespace wheelchair_sim
