#pragma once

#include <vector>

#include "wheelchair_hw/polygon.h"
#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/velocity_command.h"

namespace wheelchair_sim {

// Follows a polyline segment by segment: turns in place towards the next
// segment, then drives along it correcting heading and cross-track error,
// slowing down to stop at each waypoint.
class LineFollower {
 public:
  struct Options {
    double speed = 0.4;                 // m/s
    double turn_rate = 0.3;             // rad/s, in place
    double linear_acceleration = 0.5;   // m/s², for braking at waypoints
    double angular_acceleration = 1.0;  // rad/s², for stopping a turn
    double heading_gain = 1.5;          // rad/s per rad
    double cross_track_gain = 1.0;      // rad/s per m
    double turn_in_place_above = 0.35;  // rad of heading error
    double waypoint_tolerance = 0.05;   // m
    double heading_tolerance = 0.02;    // rad, to end a turn
  };

  LineFollower(std::vector<wheelchair_hw::Point2D> waypoints, const Options& options);

  wheelchair_hw::VelocityCommand command(const wheelchair_hw::Pose2D& pose);
  bool finished() const { return segment_ + 1 >= waypoints_.size(); }
  std::size_t segment() const { return segment_; }

 private:
  std::vector<wheelchair_hw::Point2D> waypoints_;
  Options options_;
  std::size_t segment_ = 0;
  bool turning_ = true;
};

}  // namespace wheelchair_sim
