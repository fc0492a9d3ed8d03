#pragma once

#include <cmath>

namespace wheelchair_hw {

// Wraps an angle to (-pi, pi].
inline double normalizeAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

// A planar pose (REP-103: metres, radians, counter-clockwise yaw).
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Pose2D() = default;
  Pose2D(double x_, double y_, double theta_) : x(x_), y(y_), theta(theta_) {}

  // this ⊕ other: other is expressed in this pose's frame.
  Pose2D operator*(const Pose2D& other) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * other.x - s * other.y, y + s * other.x + c * other.y,
            normalizeAngle(theta + other.theta)};
  }

  Pose2D inverse() const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {-c * x - s * y, s * x - c * y, normalizeAngle(-theta)};
  }

  // The motion from this pose to `to`, in this pose's frame: this⁻¹ ⊕ to.
  Pose2D between(const Pose2D& to) const {
    const double c = std::cos(theta), s = std::sin(theta);
    const double dx = to.x - x, dy = to.y - y;
    return {c * dx + s * dy, -s * dx + c * dy, normalizeAngle(to.theta - theta)};
  }

  // Maps a point given in this pose's frame into the parent frame.
  void transformPoint(double px, double py, double& out_x, double& out_y) const {
    const double c = std::cos(theta), s = std::sin(theta);
    out_x = x + c * px - s * py;
    out_y = y + s * px + c * py;
  }
};

}  // namespace wheelchair_hw
