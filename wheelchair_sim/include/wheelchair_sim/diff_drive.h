#pragma once

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/velocity_command.h"
#include "wheelchair_hw/wheelchair_model.h"

namespace wheelchair_sim {

// Differential-drive kinematics with the chair's velocity and acceleration
// limits. The body velocity approaches the command within the acceleration
// limits; the pose moves along the exact arc of the velocity held over a tick.
class DiffDrive {
 public:
  explicit DiffDrive(const wheelchair_hw::WheelchairModel& model) : model_(model) {}

  // The command clamped to the velocity limits (NaN commands become zero).
  wheelchair_hw::VelocityCommand limit(const wheelchair_hw::VelocityCommand& command) const;
  // The velocity after dt seconds of accelerating from `current` towards `command`.
  wheelchair_hw::VelocityCommand accelerate(const wheelchair_hw::VelocityCommand& current,
                                            const wheelchair_hw::VelocityCommand& command, double dt) const;
  // Moves `pose` along the arc of `velocity` held for dt.
  static wheelchair_hw::Pose2D integrate(const wheelchair_hw::Pose2D& pose,
                                         const wheelchair_hw::VelocityCommand& velocity, double dt);
  // Wheel angular velocities (rad/s) for a body velocity.
  void wheelVelocities(const wheelchair_hw::VelocityCommand& velocity, double& left, double& right) const;

  const wheelchair_hw::WheelchairModel& model() const { return model_; }

 private:
  wheelchair_hw::WheelchairModel model_;
};

}  // namespace wheelchair_sim
