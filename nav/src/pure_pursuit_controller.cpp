#include "wheelchair_nav/pure_pursuit_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wheelchair_nav/drivable_path.h"

namespace wheelchair_nav {

using wheelchair_hw::Pose2D;
using wheelchair_hw::VelocityCommand;

namespace {

double clamp(double v, double lo, double hi) { return std::max(lo, std::min(hi, v)); }

bool finite(const Pose2D& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }

}  // namespace

PurePursuitController::Options PurePursuitController::Options::fromModel(const wheelchair_hw::WheelchairModel& m) {
  Options o;
  o.desired_linear_velocity = m.max_linear_velocity;
  o.max_angular_velocity = m.max_angular_velocity;
  o.max_linear_acceleration = m.max_linear_acceleration;
  o.max_angular_acceleration = m.max_angular_acceleration;
  return o;
}

PurePursuitController::PurePursuitController(Options options) : options_(options) {
  const Options& o = options_;
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string("PurePursuitController: ") + name + " must be > 0");
  };
  positive(o.desired_linear_velocity, "desired_linear_velocity");
  positive(o.max_angular_velocity, "max_angular_velocity");
  positive(o.max_linear_acceleration, "max_linear_acceleration");
  positive(o.max_angular_acceleration, "max_angular_acceleration");
  positive(o.lookahead_time_s, "lookahead_time_s");
  positive(o.min_lookahead_m, "min_lookahead_m");
  positive(o.regulated_min_radius_m, "regulated_min_radius_m");
  positive(o.xy_goal_tolerance, "xy_goal_tolerance");
  positive(o.yaw_goal_tolerance, "yaw_goal_tolerance");
  if (o.max_lookahead_m < o.min_lookahead_m) throw std::invalid_argument("PurePursuitController: max_lookahead_m < min_lookahead_m");
  if (o.proximity_cost < 0 || o.proximity_cost >= Costmap::kInscribed) {
    throw std::invalid_argument("PurePursuitController: proximity_cost must be in [0, 252]");
  }
  if (!(o.proximity_min_scale > 0.0 && o.proximity_min_scale <= 1.0)) {
    throw std::invalid_argument("PurePursuitController: proximity_min_scale must be in (0, 1]");
  }
  if (!(o.collision_horizon_s >= 0.0)) throw std::invalid_argument("PurePursuitController: collision_horizon_s must be >= 0");
  positive(o.spot_tolerance_m, "spot_tolerance_m");
  positive(o.spot_yaw_tolerance, "spot_yaw_tolerance");
  positive(o.align_lateral_m, "align_lateral_m");
  if (!(o.align_margin_m >= 0.0)) throw std::invalid_argument("PurePursuitController: align_margin_m must be >= 0");
  positive(o.creep_check_m, "creep_check_m");
  if (!(o.creep_speed >= 0.0 && o.creep_speed <= o.desired_linear_velocity)) {
    throw std::invalid_argument("PurePursuitController: creep_speed must be in [0, desired_linear_velocity]");
  }
}

bool PurePursuitController::backwards(std::size_t i) const {
  if (!with_reverse_ || path_.size() < 2) return false;
  if (i + 1 >= path_.size()) i = path_.size() - 2;
  const Pose2D& a = path_[i];
  const Pose2D& b = path_[i + 1];
  return (b.x - a.x) * std::cos(a.theta) + (b.y - a.y) * std::sin(a.theta) < -1e-9;
}

void PurePursuitController::setPath(std::vector<Pose2D> path, bool with_reverse) {
  with_reverse_ = with_reverse;
  path_ = std::move(path);
  progress_ = 0;
  rotating_to_goal_ = false;
  spot_turns_.clear();
  next_spot_turn_ = 0;
  turning_ = kNotTurning;
  auto samePlace = [](const Pose2D& a, const Pose2D& b) { return std::hypot(a.x - b.x, a.y - b.y) < 1e-6; };
  for (std::size_t i = 0; i + 1 < path_.size(); ++i) {
    if (!samePlace(path_[i], path_[i + 1])) {
      // A cusp: the chair stops here before going on the other way.
      if (i > 0 && !samePlace(path_[i - 1], path_[i]) && backwards(i - 1) != backwards(i)) spot_turns_.push_back({i, i});
      continue;
    }
    std::size_t j = i + 1;
    while (j + 1 < path_.size() && samePlace(path_[j], path_[j + 1])) ++j;
    if (j + 1 < path_.size()) spot_turns_.push_back({i, j});  // a run ending at the goal is the goal's turn
    i = j;
  }
}

bool PurePursuitController::turnOnTheSpot(const Pose2D& pose, const VelocityCommand& current, double dt,
                                          const Costmap* costmap, Output& out) {
  const Options& o = options_;
  const SpotTurn& turn = spot_turns_[next_spot_turn_];
  while (turning_ <= turn.last &&
         std::fabs(wheelchair_hw::normalizeAngle(path_[turning_].theta - pose.theta)) <= o.spot_yaw_tolerance) {
    ++turning_;
  }
  if (turning_ > turn.last && std::fabs(current.angular) > o.max_angular_acceleration * dt + 1e-9) {
    // Turned: stop turning before driving on (a turn carried on would swing the chair's front).
    out.command = limitAcceleration({}, current, dt);
    out.status = Status::kFollowing;
    return true;
  }
  if (turning_ > turn.last) {
    progress_ = turn.last;
    ++next_spot_turn_;
    turning_ = kNotTurning;
    return false;
  }
  const double target = path_[turning_].theta;
  const double error = wheelchair_hw::normalizeAngle(target - pose.theta);
  if (costmap && !DrivablePath::turnFree(*costmap, pose.x, pose.y, pose.theta, target)) {
    out.status = Status::kBlocked;
    out.reason = "no room to turn on the spot";
    out.command = limitAcceleration({}, current, dt);
    return true;
  }
  const double w = std::min(o.max_angular_velocity, std::sqrt(2.0 * o.max_angular_acceleration * std::fabs(error)));
  out.command = limitAcceleration({0.0, std::copysign(w, error)}, current, dt);
  out.status = Status::kFollowing;
  return true;
}

void PurePursuitController::clear() { setPath({}); }

VelocityCommand PurePursuitController::limitAcceleration(const VelocityCommand& wanted, const VelocityCommand& current,
                                                         double dt) const {
  const double dv = options_.max_linear_acceleration * dt;
  const double dw = options_.max_angular_acceleration * dt;
  VelocityCommand v;
  v.linear = clamp(wanted.linear, current.linear - dv, current.linear + dv);
  v.angular = clamp(wanted.angular, current.angular - dw, current.angular + dw);
  return v;
}

bool PurePursuitController::pathClear(std::size_t from, std::size_t last, double distance, const Costmap& costmap) const {
  double along = 0.0;
  for (std::size_t i = from; i <= last && i < path_.size(); ++i) {
    if (i > from) along += std::hypot(path_[i].x - path_[i - 1].x, path_[i].y - path_[i - 1].y);
    if (along > distance) break;
    if (costmap.footprintInCollision(path_[i])) return false;
  }
  return true;
}

bool PurePursuitController::arcCollides(const Pose2D& pose, const VelocityCommand& v, double max_distance,
                                        const Costmap& costmap) const {
  // Up to the lookahead point at most (as nav2's controller does): further on
  // the path bends away from the arc.
  double horizon = options_.collision_horizon_s;
  if (std::fabs(v.linear) > 1e-6) horizon = std::min(horizon, max_distance / std::fabs(v.linear));
  if (horizon <= 0.0) return false;
  // Steps of about a cell along the arc, and of 3 degrees of turn (the
  // footprint's front corners, 0.77 m out, move 4 cm in that).
  const double step_len = std::max(std::fabs(v.linear) * horizon / costmap.resolution(),
                                   std::fabs(v.angular) * horizon / (3.0 * M_PI / 180.0));
  const int steps = std::max(1, static_cast<int>(std::ceil(step_len)));
  // Turning on the spot, or nearly: the whole footprint (Costmap's side slack).
  const bool spot = costmap.options().side_slack_m > 0.0 && std::fabs(v.linear) < 0.05 && std::fabs(v.angular) > 1e-6;
  for (int i = 1; i <= steps; ++i) {
    const double t = horizon * i / steps;
    Pose2D p;
    if (std::fabs(v.angular) < 1e-6) {
      p = {pose.x + v.linear * t * std::cos(pose.theta), pose.y + v.linear * t * std::sin(pose.theta), pose.theta};
    } else {
      const double r = v.linear / v.angular;
      const double th = pose.theta + v.angular * t;
      p = {pose.x + r * (std::sin(th) - std::sin(pose.theta)), pose.y - r * (std::cos(th) - std::cos(pose.theta)), th};
    }
    if (costmap.footprintInCollision(p)) return true;
    if (spot && costmap.wholeFootprintInCollision(p)) return true;
  }
  return false;
}

PurePursuitController::Output PurePursuitController::compute(const Pose2D& pose, const VelocityCommand& current,
                                                             double dt, const Costmap* costmap) {
  const Options& o = options_;
  Output out;
  if (path_.empty()) {
    out.reason = "no path";
    return out;
  }
  if (!finite(pose) || !(dt > 0.0) || !std::isfinite(dt)) {
    out.status = Status::kBlocked;
    out.reason = "bad pose or time step";
    return out;
  }
  const Pose2D& goal = path_.back();
  out.distance_to_goal = std::hypot(goal.x - pose.x, goal.y - pose.y);

  // At the goal's position: turn to its heading, then done.
  if (out.distance_to_goal <= o.xy_goal_tolerance || rotating_to_goal_) {
    rotating_to_goal_ = true;
    const double yaw_error = wheelchair_hw::normalizeAngle(goal.theta - pose.theta);
    if (std::fabs(yaw_error) <= o.yaw_goal_tolerance) {
      out.status = Status::kGoalReached;
      out.command = limitAcceleration({}, current, dt);
      return out;
    }
    // No room to turn to the goal's heading: done where it is (turning would touch a wall).
    if (costmap && !DrivablePath::turnFree(*costmap, pose.x, pose.y, pose.theta, goal.theta)) {
      out.status = Status::kGoalReached;
      out.reason = "no room to turn to the goal's heading";
      out.command = limitAcceleration({}, current, dt);
      return out;
    }
    out.status = Status::kRotatingToGoal;
    // Slow enough to stop within the tolerance: w^2 / (2 a) <= |error|.
    const double w = std::min(o.max_angular_velocity, std::sqrt(2.0 * o.max_angular_acceleration * std::fabs(yaw_error)));
    out.command = limitAcceleration({0.0, std::copysign(w, yaw_error)}, current, dt);
    return out;
  }

  if (turning_ != kNotTurning && turnOnTheSpot(pose, current, dt, costmap, out)) return out;

  // Progress: the nearest path pose ahead of the last one (within a window, so
  // a path crossing itself is not short-cut), not past the next turn on the spot.
  const bool spot_ahead = next_spot_turn_ < spot_turns_.size();
  const std::size_t spot = spot_ahead ? spot_turns_[next_spot_turn_].first : path_.size() - 1;
  std::size_t best = progress_;
  double best_d = 1e300;
  const std::size_t window_end = std::min({path_.size(), progress_ + 200, spot + 1});
  for (std::size_t i = progress_; i < window_end; ++i) {
    const double d = std::hypot(path_[i].x - pose.x, path_[i].y - pose.y);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  progress_ = best;

  // Backing: angles from the chair's back.
  const bool reverse = backwards(spot_ahead && progress_ == spot && progress_ > 0 ? progress_ - 1 : progress_);
  double to_spot = 1e9;
  if (spot_ahead) {
    to_spot = std::hypot(path_[spot].x - pose.x, path_[spot].y - pose.y);
    const Pose2D at_spot = pose.between(path_[spot]);
    const bool passed = reverse ? at_spot.x >= 0.0 : at_spot.x <= 0.0;
    // Within the tolerance but with no room to turn yet (the turn may have
    // been planned with none to spare): on to the point itself first.
    const SpotTurn& turn = spot_turns_[next_spot_turn_];
    auto room = [&] {
      return passed || !costmap || turn.last == turn.first ||
             DrivablePath::turnFree(*costmap, pose.x, pose.y, pose.theta, path_[turn.first + 1].theta);
    };
    if ((to_spot <= o.spot_tolerance_m && room()) || (to_spot <= 3.0 * o.spot_tolerance_m && passed)) {
      progress_ = spot;
      turning_ = spot + 1;
      if (turnOnTheSpot(pose, current, dt, costmap, out)) return out;
      return compute(pose, current, dt, costmap);  // the turn was done already: go on along the path
    }
  }

  // The command towards the path point a lookahead ahead.
  struct Aim {
    VelocityCommand wanted;
    double angle = 0.0;    // of the point off the heading (off the back when reversing)
    double carrot = 0.0;   // distance to it
    bool on_the_spot = false;
  };
  auto aim = [&](double lookahead) {
    Aim a;
    std::size_t target = progress_;
    while (target < spot && std::hypot(path_[target].x - pose.x, path_[target].y - pose.y) < lookahead) {
      ++target;
    }
    const Pose2D local = pose.between(path_[target]);
    a.angle = reverse ? std::atan2(-local.y, -local.x) : std::atan2(local.y, local.x);
    a.carrot = std::hypot(local.x, local.y);
    a.on_the_spot = std::fabs(a.angle) > o.rotate_to_heading_angle;
    if (a.on_the_spot) {
      a.wanted = {0.0, std::copysign(o.max_angular_velocity, a.angle)};
      return a;
    }
    const double l2 = local.x * local.x + local.y * local.y;
    const double curvature = l2 > 1e-9 ? 2.0 * local.y / l2 : 0.0;
    double v = o.desired_linear_velocity;
    // Curvature regulation.
    const double radius = std::fabs(curvature) > 1e-9 ? 1.0 / std::fabs(curvature) : 1e9;
    if (radius < o.regulated_min_radius_m) v *= radius / o.regulated_min_radius_m;
    // Proximity regulation.
    if (costmap) {
      const int c = costmap->costAt(pose.x, pose.y);
      if (c > o.proximity_cost && c != Costmap::kUnknown) {
        const double f = std::min(1.0, double(c - o.proximity_cost) / double(Costmap::kInscribed - o.proximity_cost));
        v *= 1.0 - f * (1.0 - o.proximity_min_scale);
      }
    }
    // Approach regulation, at the goal and at a turn on the spot.
    const double approach = std::min(out.distance_to_goal, to_spot);
    if (approach < o.approach_distance_m) {
      v = std::min(v, std::max(o.min_approach_velocity, o.desired_linear_velocity * approach / o.approach_distance_m));
    }
    // The angular limit caps the speed on a curve.
    if (reverse) v = -v;
    double w = v * curvature;
    if (std::fabs(w) > o.max_angular_velocity) {
      w = std::copysign(o.max_angular_velocity, w);
      v = std::fabs(curvature) > 1e-9 ? std::copysign(o.max_angular_velocity / std::fabs(curvature), v) : v;
    }
    a.wanted = {v, w};
    return a;
  };

  const double speed = std::max(std::fabs(current.linear), 0.5 * o.desired_linear_velocity);
  double lookahead = clamp(speed * o.lookahead_time_s, o.min_lookahead_m, o.max_lookahead_m);
  Aim a = aim(lookahead);
  out.command = limitAcceleration(a.wanted, current, dt);
  // The arc is checked up to the point aimed at, but never short of where
  // the chair could stop.
  auto collides = [&](const Aim& x, const VelocityCommand& command) {
    const double stopping = command.linear * command.linear / (2.0 * o.max_linear_acceleration);
    return arcCollides(pose, command, std::max({x.carrot, stopping + costmap->resolution(), costmap->resolution()}),
                       *costmap);
  };
  if (costmap && collides(a, out.command)) {
    // The arc to the point cuts a corner the path goes round (a narrow door
    // met at an angle): aim at nearer points, down to min_lookahead_m / 4,
    // so that the chair keeps to the path, which was planned clear.
    bool found = false;
    while (!found && o.shorter_lookahead && lookahead > 0.25 * o.min_lookahead_m + 1e-9) {
      lookahead = std::max(0.25 * o.min_lookahead_m, 0.5 * lookahead);
      const Aim nearer = aim(lookahead);
      const VelocityCommand command = limitAcceleration(nearer.wanted, current, dt);
      if (!collides(nearer, command)) {
        a = nearer;
        out.command = command;
        found = true;
      }
    }
    // Where the chair is on the path (within align_lateral_m) and how far it is turned off it.
    const Pose2D& near = path_[progress_];
    const double lateral = near.between(pose).y;
    const double yaw_error = wheelchair_hw::normalizeAngle(near.theta - pose.theta);
    const bool on_path = std::fabs(lateral) <= o.align_lateral_m;
    if (!found && o.align_when_blocked && on_path && std::fabs(yaw_error) > o.spot_yaw_tolerance &&
        std::fabs(yaw_error) <= o.rotate_to_heading_angle &&
        DrivablePath::turnFree(*costmap, pose.x, pose.y, pose.theta, near.theta, o.align_margin_m)) {
      // Turned a little off the path: in a tight door a few degrees swing the
      // front corners out by centimetres. Turn to the path's heading on the
      // spot (its straight runs are clear along that heading).
      const double w = std::min(o.max_angular_velocity, std::sqrt(2.0 * o.max_angular_acceleration * std::fabs(yaw_error)));
      out.command = limitAcceleration({0.0, std::copysign(w, yaw_error)}, current, dt);
      out.status = Status::kFollowing;
      return out;
    }
    if (!found && o.creep_speed > 0.0 && on_path && std::fabs(yaw_error) <= o.spot_yaw_tolerance &&
        pathClear(progress_, spot, o.creep_check_m, *costmap)) {
      // On the path and along it: a path planned with no margin to spare (a
      // door the chair just fits) has no room for the arc's deviation. Creep
      // along it while its next creep_check_m are clear of the footprint.
      const Aim nearest = aim(0.25 * o.min_lookahead_m);
      if (!nearest.on_the_spot && std::fabs(nearest.wanted.linear) > 1e-6) {
        const double scale = std::min(1.0, o.creep_speed / std::fabs(nearest.wanted.linear));
        out.command = limitAcceleration({nearest.wanted.linear * scale, nearest.wanted.angular * scale}, current, dt);
        out.status = Status::kFollowing;
        return out;
      }
    }
    if (!found) {
      // Too near a wall to turn on the spot: turn on the tightest forward arc
      // instead, when that is clear for a while (it leads away from the wall).
      if (a.on_the_spot && !reverse) {
        const double w = std::copysign(o.max_angular_velocity, a.angle);
        const VelocityCommand arc = limitAcceleration({o.max_angular_velocity * o.regulated_min_radius_m, w}, current, dt);
        if (!arcCollides(pose, arc, 0.5, *costmap)) {
          out.command = arc;
          out.status = Status::kFollowing;
          return out;
        }
      }
      out.status = Status::kBlocked;
      out.reason = "obstacle on the path ahead";
      out.command = limitAcceleration({}, current, dt);
      return out;
    }
  }
  out.status = Status::kFollowing;
  return out;
}

}  // namespace wheelchair_nav
