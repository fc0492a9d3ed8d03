#include "wheelchair_hw/motor_commander.h"

#include <algorithm>
#include <cmath>

namespace wheelchair_hw {
namespace {

double clampAbs(double v, double limit) { return limit > 0.0 ? std::clamp(v, -limit, limit) : v; }

double finiteOrZero(double v) { return std::isfinite(v) ? v : 0.0; }

// Moves `from` toward `to` by at most `step`.
double ramp(double from, double to, double step) {
  if (step <= 0.0) return to;
  return from + std::clamp(to - from, -step, step);
}

}  // namespace

MotorCommander::Options MotorCommander::Options::fromModel(const WheelchairModel& model) {
  Options o;
  o.wheel_separation = model.wheel_separation;
  o.wheel_diameter = model.wheel_diameter;
  o.max_linear_velocity = model.max_linear_velocity;
  o.max_angular_velocity = model.max_angular_velocity;
  o.max_linear_acceleration = model.max_linear_acceleration;
  o.max_angular_acceleration = model.max_angular_acceleration;
  return o;
}

MotorCommander::MotorCommander() : MotorCommander(Options()) {}

MotorCommander::MotorCommander(Options options) : options_(std::move(options)) {}

double MotorCommander::now() const { return options_.clock ? options_.clock() : steadySeconds(); }

void MotorCommander::command(const VelocityCommand& target) {
  const double t = now();
  std::lock_guard<std::mutex> lock(mutex_);
  target_.linear = clampAbs(finiteOrZero(target.linear), options_.max_linear_velocity);
  target_.angular = clampAbs(finiteOrZero(target.angular), options_.max_angular_velocity);
  have_command_ = true;
  last_command_ = t;
}

void MotorCommander::estop() {
  std::lock_guard<std::mutex> lock(mutex_);
  estop_ = true;
  output_ = VelocityCommand();
  target_ = VelocityCommand();
}

void MotorCommander::release() {
  std::lock_guard<std::mutex> lock(mutex_);
  estop_ = false;
  // A fresh command is needed after a release: the old one is forgotten.
  target_ = VelocityCommand();
  have_command_ = false;
}

WheelCommand MotorCommander::toWheels(const VelocityCommand& b) const {
  const double r = 0.5 * options_.wheel_diameter;
  const double half = 0.5 * options_.wheel_separation;
  WheelCommand w;
  w.left_velocity = (b.linear - b.angular * half) / r;
  w.right_velocity = (b.linear + b.angular * half) / r;
  const double limit = options_.max_wheel_velocity;
  const double peak = std::max(std::fabs(w.left_velocity), std::fabs(w.right_velocity));
  if (limit > 0.0 && peak > limit) {
    // Scale both wheels alike: the curvature is kept.
    w.left_velocity *= limit / peak;
    w.right_velocity *= limit / peak;
  }
  return w;
}

WheelCommand MotorCommander::update() {
  const double t = now();
  std::lock_guard<std::mutex> lock(mutex_);
  const double dt = updated_ ? std::clamp(t - last_update_, 0.0, 0.1) : 0.0;
  last_update_ = t;
  updated_ = true;
  const bool stale = !have_command_ || t - last_command_ >= options_.watchdog_timeout_s;
  if (stale && have_command_ && !tripped_) ++trips_;
  tripped_ = stale && have_command_;
  if (estop_ || stale) {
    output_ = VelocityCommand();
    return WheelCommand();
  }
  output_.linear = ramp(output_.linear, target_.linear, options_.max_linear_acceleration * dt);
  output_.angular = ramp(output_.angular, target_.angular, options_.max_angular_acceleration * dt);
  return toWheels(output_);
}

bool MotorCommander::estopped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return estop_;
}

bool MotorCommander::watchdogTripped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return tripped_;
}

VelocityCommand MotorCommander::output() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return output_;
}

uint64_t MotorCommander::watchdogTrips() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return trips_;
}

}  // namespace wheelchair_hw
