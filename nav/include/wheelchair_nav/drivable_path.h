#pragma once

#include <vector>

#include "wheelchair_hw/polygon.h"
#include "wheelchair_hw/pose2d.h"
#include "wheelchair_nav/costmap.h"

namespace wheelchair_nav {

// A path as a differential drive follows it: straight runs with the chair
// facing along them (or backing along them, facing away), and turns on the
// spot between them (consecutive poses at one position), which
// PurePursuitController drives as such.
class DrivablePath {
 public:
  // waypoint_spacing_m: between the poses of a straight run; turns up to
  // spot_turn_rad are left to the controller (no poses of their own).
  DrivablePath(double waypoint_spacing_m, double spot_turn_rad);

  void start(const wheelchair_hw::Pose2D& pose);
  // Turns on the spot to `heading` (always: even a small turn gets its poses).
  void turnTo(double heading, bool always);
  // Straight from the last pose to (x, y), facing along.
  void driveTo(double x, double y) { moveTo(x, y, false); }
  // The same, or backing to (x, y) facing away from it (reverse).
  void moveTo(double x, double y, bool reverse);
  // The goal's pose last: the controller turns to its heading there.
  void finish(const wheelchair_hw::Pose2D& goal);

  const std::vector<wheelchair_hw::Pose2D>& poses() const { return poses_; }
  std::vector<wheelchair_hw::Pose2D>& poses() { return poses_; }
  double heading() const { return heading_; }
  double length() const { return length_; }

  // The length of a path's positions (m).
  static double length(const std::vector<wheelchair_hw::Pose2D>& path);
  // How long a chair at `pose` takes to drive path[from..] at `speed` (m/s),
  // turning at `turn_rate` (rad/s): first to path[from]'s heading, then
  // through every change of heading along it (s).
  static double driveTime(const std::vector<wheelchair_hw::Pose2D>& path, std::size_t from,
                          const wheelchair_hw::Pose2D& pose, double speed, double turn_rate);
  // Whether the footprint at `pose` is clear, and keeps `margin` (m) from
  // every lethal cell (0: only clear). `whole`: the footprint without the
  // costmap's side slack.
  static bool clear(const Costmap& costmap, const wheelchair_hw::Pose2D& pose, double margin = 0.0,
                    bool whole = false);
  // Whether turning on the spot at (x, y) from `from` to `to` (the shorter
  // way) keeps the whole footprint clear (no side slack: the corners sweep
  // out), checked every 3 degrees. The pose it
  // turns from is not checked: the chair stands there (a map error, or a
  // conservative cell test, may show it touching a wall it can turn away from).
  static bool turnFree(const Costmap& costmap, double x, double y, double from, double to, double margin = 0.0);
  // Whether the chair can end at `pose` by turning on the spot there: in
  // one of `headings` evenly spaced headings the footprint fits in at its
  // position, it turns to the pose's heading free.
  static bool turnsInto(const Costmap& costmap, const wheelchair_hw::Pose2D& pose, int headings = 32);
  // Whether driving straight from (ax, ay) to (bx, by) facing along (or
  // backing, facing away: reverse) keeps the footprint clear (checked every
  // quarter metre: a translation along the heading sweeps no more than its
  // two ends when shorter than the footprint).
  static bool straightFree(const Costmap& costmap, double ax, double ay, double bx, double by, bool reverse = false,
                           double margin = 0.0);

  // Through the vertices in turn from start to goal (straight runs between
  // them, turns on the spot at them, the goal's heading at the end); false
  // when a run or a turn is not clear.
  static bool throughVertices(const Costmap& costmap, const wheelchair_hw::Pose2D& start,
                              const std::vector<wheelchair_hw::Point2D>& vertices, const wheelchair_hw::Pose2D& goal,
                              double waypoint_spacing_m, double spot_turn_rad, std::vector<wheelchair_hw::Pose2D>& path);

 private:
  double spacing_;
  double spot_turn_rad_;
  std::vector<wheelchair_hw::Pose2D> poses_;
  double heading_ = 0.0;
  double length_ = 0.0;
};

}  // namespace wheelchair_nav
