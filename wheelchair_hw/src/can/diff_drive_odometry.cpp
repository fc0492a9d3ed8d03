#include "wheelchair_hw/diff_drive_odometry.h"

#include <cmath>

namespace wheelchair_hw {

DiffDriveOdometry::Options DiffDriveOdometry::Options::fromModel(const WheelchairModel& model) {
  Options o;
  o.wheel_separation = model.wheel_separation;
  o.wheel_diameter = model.wheel_diameter;
  return o;
}

DiffDriveOdometry::DiffDriveOdometry() : DiffDriveOdometry(Options()) {}

DiffDriveOdometry::DiffDriveOdometry(Options options) : options_(options) {}

int64_t DiffDriveOdometry::wrapDelta(int64_t now, int64_t before, int bits) {
  const uint64_t d = static_cast<uint64_t>(now) - static_cast<uint64_t>(before);
  if (bits <= 0 || bits >= 64) return static_cast<int64_t>(d);
  const uint64_t mask = (uint64_t{1} << bits) - 1;
  uint64_t m = d & mask;
  // Into [-2^(bits-1), 2^(bits-1)): the shorter way round.
  if (m & (uint64_t{1} << (bits - 1))) m |= ~mask;
  return static_cast<int64_t>(m);
}

void DiffDriveOdometry::reset(const Pose2D& pose) {
  pose_ = pose;
  initialised_ = false;
  linear_ = angular_ = 0.0;
  distance_ = 0.0;
}

void DiffDriveOdometry::integrate(double dl, double dr, double dt) {
  const double ds = 0.5 * (dl + dr);
  const double dth = (dr - dl) / options_.wheel_separation;
  // Midpoint heading: exact for constant wheel speeds to second order.
  const double mid = pose_.theta + 0.5 * dth;
  pose_.x += ds * std::cos(mid);
  pose_.y += ds * std::sin(mid);
  pose_.theta = normalizeAngle(pose_.theta + dth);
  distance_ += std::fabs(ds);
  if (dt > 0.0) {
    const double a = options_.velocity_smoothing;
    linear_ = a * linear_ + (1.0 - a) * ds / dt;
    angular_ = a * angular_ + (1.0 - a) * dth / dt;
  }
}

bool DiffDriveOdometry::update(const WheelState& s) {
  if (!s.has_ticks && !s.has_velocities) return false;
  if (initialised_ && s.stamp < last_stamp_) return false;
  if (!initialised_) {
    initialised_ = true;
    last_stamp_ = s.stamp;
    last_left_ = s.left_ticks;
    last_right_ = s.right_ticks;
    if (s.has_velocities) {
      const double r = 0.5 * options_.wheel_diameter;
      linear_ = 0.5 * r * (s.left_velocity + s.right_velocity);
      angular_ = r * (s.right_velocity - s.left_velocity) / options_.wheel_separation;
    }
    return true;
  }
  const double dt = s.stamp - last_stamp_;
  last_stamp_ = s.stamp;
  if (s.has_ticks) {
    const double metres_per_tick = M_PI * options_.wheel_diameter / options_.ticks_per_revolution;
    const int64_t dl = wrapDelta(s.left_ticks, last_left_, options_.counter_bits);
    const int64_t dr = wrapDelta(s.right_ticks, last_right_, options_.counter_bits);
    last_left_ = s.left_ticks;
    last_right_ = s.right_ticks;
    integrate(static_cast<double>(dl) * metres_per_tick, static_cast<double>(dr) * metres_per_tick, dt);
  } else {
    const double r = 0.5 * options_.wheel_diameter;
    integrate(s.left_velocity * r * dt, s.right_velocity * r * dt, dt);
  }
  return true;
}

}  // namespace wheelchair_hw
