#include "wheelchair_sim/diff_drive.h"

#include <algorithm>
#include <cmath>

namespace wheelchair_sim {

using wheelchair_hw::Pose2D;
using wheelchair_hw::VelocityCommand;

namespace {
double clampFinite(double v, double limit) { return std::isfinite(v) ? std::clamp(v, -limit, limit) : 0.0; }

double approach(double current, double target, double max_step) {
  return current + std::clamp(target - current, -max_step, max_step);
}
}  // namespace

VelocityCommand DiffDrive::limit(const VelocityCommand& c) const {
  return {clampFinite(c.linear, model_.max_linear_velocity), clampFinite(c.angular, model_.max_angular_velocity)};
}

VelocityCommand DiffDrive::accelerate(const VelocityCommand& current, const VelocityCommand& command,
                                      double dt) const {
  const VelocityCommand target = limit(command);
  return {approach(current.linear, target.linear, model_.max_linear_acceleration * dt),
          approach(current.angular, target.angular, model_.max_angular_acceleration * dt)};
}

Pose2D DiffDrive::integrate(const Pose2D& p, const VelocityCommand& v, double dt) {
  const double dtheta = v.angular * dt;
  double dx, dy;
  if (std::fabs(dtheta) < 1e-9) {
    // Straight line (second-order term keeps tiny turns exact enough).
    const double mid = p.theta + 0.5 * dtheta;
    dx = v.linear * dt * std::cos(mid);
    dy = v.linear * dt * std::sin(mid);
  } else {
    const double r = v.linear / v.angular;
    dx = r * (std::sin(p.theta + dtheta) - std::sin(p.theta));
    dy = -r * (std::cos(p.theta + dtheta) - std::cos(p.theta));
  }
  return {p.x + dx, p.y + dy, wheelchair_hw::normalizeAngle(p.theta + dtheta)};
}

void DiffDrive::wheelVelocities(const VelocityCommand& v, double& left, double& right) const {
  const double radius = 0.5 * model_.wheel_diameter;
  left = (v.linear - 0.5 * model_.wheel_separation * v.angular) / radius;
  right = (v.linear + 0.5 * model_.wheel_separation * v.angular) / radius;
}

}  // namespace wheelchair_sim
