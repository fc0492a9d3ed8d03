#include "wheelchair_sim/line_follower.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wheelchair_sim {

using wheelchair_hw::normalizeAngle;
using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;
using wheelchair_hw::VelocityCommand;

LineFollower::LineFollower(std::vector<Point2D> waypoints, const Options& options)
    : waypoints_(std::move(waypoints)), options_(options) {
  if (waypoints_.size() < 2) throw std::invalid_argument("a line needs at least two waypoints");
  for (std::size_t i = 0; i + 1 < waypoints_.size(); ++i) {
    if (std::hypot(waypoints_[i + 1].x - waypoints_[i].x, waypoints_[i + 1].y - waypoints_[i].y) < 1e-6) {
      throw std::invalid_argument("consecutive waypoints " + std::to_string(i) + " and " + std::to_string(i + 1) +
                                  " coincide");
    }
  }
}

VelocityCommand LineFollower::command(const Pose2D& pose) {
  const Options& o = options_;
  for (int guard = 0; guard < 4 && !finished(); ++guard) {
    const Point2D& a = waypoints_[segment_];
    const Point2D& b = waypoints_[segment_ + 1];
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    const double ux = (b.x - a.x) / length, uy = (b.y - a.y) / length;
    const double heading_error = normalizeAngle(std::atan2(uy, ux) - pose.theta);
    const double along = (pose.x - a.x) * ux + (pose.y - a.y) * uy;
    const double remaining = length - along;
    const double cross = ux * (pose.y - a.y) - uy * (pose.x - a.x);  // left of the line is positive

    if (!turning_ && remaining < o.waypoint_tolerance) {
      ++segment_;
      turning_ = true;
      continue;
    }
    if (!turning_ && std::fabs(heading_error) > o.turn_in_place_above) turning_ = true;
    if (turning_) {
      if (std::fabs(heading_error) <= o.heading_tolerance) {
        turning_ = false;
      } else {
        // Fastest turn that can still stop on the heading.
        const double rate = std::min(o.turn_rate, std::sqrt(2.0 * o.angular_acceleration * std::fabs(heading_error)));
        return {0.0, std::copysign(rate, heading_error)};
      }
    }
    const double speed = std::min(o.speed, std::sqrt(2.0 * o.linear_acceleration * std::max(0.0, remaining)));
    const double turn = std::clamp(o.heading_gain * heading_error - o.cross_track_gain * cross, -o.turn_rate, o.turn_rate);
    return {speed, turn};
  }
  return {0.0, 0.0};
}

}  // namespace wheelchair_sim
