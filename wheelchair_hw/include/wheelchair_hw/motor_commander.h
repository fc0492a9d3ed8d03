#pragma once

#include <cstdint>
#include <mutex>

#include "wheelchair_hw/can_clock.h"
#include "wheelchair_hw/velocity_command.h"
#include "wheelchair_hw/wheel_state.h"
#include "wheelchair_hw/wheelchair_model.h"

namespace wheelchair_hw {

// Turns body velocity commands (cmd_vel) into wheel velocity commands with
// velocity and acceleration limits. Safety: with no command for
// watchdog_timeout_s, or while the e-stop is latched, the output is zero at
// once (not ramped). Thread-safe: command() and update() may run on different
// threads.
class MotorCommander {
 public:
  struct Options {
    double wheel_separation = 0.572;         // m
    double wheel_diameter = 0.368;           // m
    double max_linear_velocity = 0.4;        // m/s
    double max_angular_velocity = 0.3;       // rad/s
    double max_linear_acceleration = 0.5;    // m/s^2
    double max_angular_acceleration = 1.0;   // rad/s^2
    double max_wheel_velocity = 0.0;         // rad/s per wheel; 0 = no extra limit
    double watchdog_timeout_s = 0.25;
    CanClock clock;                          // default: steady clock

    static Options fromModel(const WheelchairModel& model);
  };

  MotorCommander();
  explicit MotorCommander(Options options);

  // A new body velocity target; non-finite values count as 0.
  void command(const VelocityCommand& target);
  // Latches zero output until release().
  void estop();
  void release();
  // Advances the ramp to the clock's now and returns the wheel command.
  WheelCommand update();

  bool estopped() const;
  bool watchdogTripped() const;
  VelocityCommand output() const;  // body velocity after the limits
  uint64_t watchdogTrips() const;

 private:
  double now() const;
  WheelCommand toWheels(const VelocityCommand& body) const;

  Options options_;
  mutable std::mutex mutex_;
  VelocityCommand target_;
  VelocityCommand output_;
  bool have_command_ = false;
  double last_command_ = 0.0;
  double last_update_ = 0.0;
  bool updated_ = false;
  bool estop_ = false;
  bool tripped_ = false;
  uint64_t trips_ = 0;
};

}  // namespace wheelchair_hw
