#pragma once

#include <string>
#include <vector>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/velocity_command.h"
#include "wheelchair_hw/wheelchair_model.h"
#include "wheelchair_nav/costmap.h"

namespace wheelchair_nav {

// Regulated pure pursuit (as nav2's controller does it): steer for a point a
// lookahead ahead on the path, slow down in curves, near obstacles and near
// the goal, turn on the spot when the path points away, stop in front of a
// collision the live costmap shows on the arc ahead (after trying to keep
// closer to the path, which a door the chair just fits needs). Honours the chair's
// velocity and acceleration limits. Where the path turns on the spot (poses
// at one position, as LatticePlanner gives them), the chair drives to that
// point and turns through their headings there before going on; it backs
// along the moves a pose faces away from, when asked to.
class PurePursuitController {
 public:
  struct Options {
    double desired_linear_velocity = 0.4;   // m/s
    double max_angular_velocity = 0.3;      // rad/s
    double max_linear_acceleration = 0.5;   // m/s^2
    double max_angular_acceleration = 1.0;  // rad/s^2
    double lookahead_time_s = 1.5;          // lookahead = speed * this, clamped:
    double min_lookahead_m = 0.4;
    double max_lookahead_m = 1.0;
    // Curvature regulation: below this turning radius the speed scales down.
    double regulated_min_radius_m = 0.9;
    // Proximity regulation: costs above this (0..252) at the chair slow it,
    // down to proximity_min_scale at the inscribed cost.
    int proximity_cost = 160;
    double proximity_min_scale = 0.4;
    // Approach regulation: within this distance of the goal the speed scales
    // with the distance, not below min_approach_velocity.
    double approach_distance_m = 0.8;
    double min_approach_velocity = 0.05;
    // Turn on the spot when the lookahead point is further off the heading.
    double rotate_to_heading_angle = 0.8;  // rad
    double xy_goal_tolerance = 0.2;        // m
    double yaw_goal_tolerance = 0.25;      // rad
    // The arc of the command is checked this far ahead (s) with the footprint,
    // but not beyond the lookahead point (nor short of where the chair can stop).
    double collision_horizon_s = 1.5;
    // When that arc collides, aim at nearer points of the path (halving the
    // lookahead down to min_lookahead_m / 4) before stopping as blocked.
    bool shorter_lookahead = true;
    // Then, when the chair is within align_lateral_m of the path but turned
    // off its heading, turn on the spot to that heading (where the turn keeps
    // align_margin_m from obstacles) before stopping.
    bool align_when_blocked = true;
    double align_lateral_m = 0.03;
    double align_margin_m = 0.02;
    // Or, so near the path and along it (within spot_yaw_tolerance), creep
    // along it at this speed (m/s; 0: never) while its poses over the next
    // creep_check_m are clear of the footprint.
    double creep_speed = 0.1;
    double creep_check_m = 0.3;
    // A turn on the spot starts within this distance of its point (or a few
    // times it, once the point is behind), and each of its headings is
    // reached within spot_yaw_tolerance.
    double spot_tolerance_m = 0.02;
    double spot_yaw_tolerance = 0.03;  // rad

    static Options fromModel(const wheelchair_hw::WheelchairModel& model);
  };

  enum class Status { kFollowing, kRotatingToGoal, kGoalReached, kBlocked, kNoPath };

  struct Output {
    wheelchair_hw::VelocityCommand command;
    Status status = Status::kNoPath;
    std::string reason;  // with kBlocked and kNoPath
    double distance_to_goal = 0.0;
  };

  // Throws std::invalid_argument naming a bad option.
  PurePursuitController() : PurePursuitController(Options()) {}
  explicit PurePursuitController(Options options);

  // A new path (map frame); the last pose is the goal. Resets the progress
  // along it. with_reverse: where a pose faces away from its move, the chair
  // backs along it (stopping where the path turns from forwards to backwards);
  // off, it turns round to drive every move forwards.
  void setPath(std::vector<wheelchair_hw::Pose2D> path, bool with_reverse = false);
  const std::vector<wheelchair_hw::Pose2D>& path() const { return path_; }
  // Index of the path pose nearest the chair (it never moves back).
  std::size_t progress() const { return progress_; }
  void clear();

  // One control step: the pose in the map frame, the velocity the chair is
  // doing and the step length. The costmap (with the live scans) may be null.
  Output compute(const wheelchair_hw::Pose2D& pose, const wheelchair_hw::VelocityCommand& current, double dt,
                 const Costmap* costmap);

  const Options& options() const { return options_; }
  // Within the goal's xy tolerance once: only turning to its heading is left
  // (kGoalReached without that turn, with a reason, when there is no room for it).
  bool rotatingToGoal() const { return rotating_to_goal_; }
  // Turning on the spot at one of the path's turns.
  bool turningOnTheSpot() const { return turning_ != kNotTurning; }
  // The heading it is turning to then.
  double spotTurnTarget() const { return turning_ < path_.size() ? path_[turning_].theta : 0.0; }

 private:
  wheelchair_hw::VelocityCommand limitAcceleration(const wheelchair_hw::VelocityCommand& wanted,
                                                   const wheelchair_hw::VelocityCommand& current, double dt) const;
  // The path's poses from index `from` to `last`, over `distance` (m) at most, are clear.
  bool pathClear(std::size_t from, std::size_t last, double distance, const Costmap& costmap) const;
  bool arcCollides(const wheelchair_hw::Pose2D& pose, const wheelchair_hw::VelocityCommand& v, double max_distance,
                   const Costmap& costmap) const;

  // One step of a turn on the spot; false when the turn is done.
  bool turnOnTheSpot(const wheelchair_hw::Pose2D& pose, const wheelchair_hw::VelocityCommand& current, double dt,
                     const Costmap* costmap, Output& out);

  static constexpr std::size_t kNotTurning = static_cast<std::size_t>(-1);
  struct SpotTurn {
    std::size_t first, last;  // path indices of the poses at its point
  };

  Options options_;
  std::vector<wheelchair_hw::Pose2D> path_;
  std::size_t progress_ = 0;  // index of the path pose nearest the chair, never moving back
  bool rotating_to_goal_ = false;
  bool backwards(std::size_t i) const;  // the move from pose i on is backwards

  bool with_reverse_ = false;
  std::vector<SpotTurn> spot_turns_;  // in path order, the goal's own excluded; also the cusps (first == last)
  std::size_t next_spot_turn_ = 0;
  std::size_t turning_ = kNotTurning;  // path index of the heading being turned to
};

}  // namespace wheelchair_nav
