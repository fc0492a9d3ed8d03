#include "wheelchair_nav/navigator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "wheelchair_nav/drivable_path.h"

namespace wheelchair_nav {

using wheelchair_hw::Pose2D;
using wheelchair_hw::VelocityCommand;

Navigator::Navigator(Options options)
    : options_(options),
      controller_(options_.controller),
      ompl_(options_.planner),
      replanner_(replannerOptions(options_)),
      grid_(options_.grid),
      lattice_(latticeOptions(options_)) {
  const Options& o = options_;
  if (!(o.replan_interval_s > 0.0)) throw std::invalid_argument("Navigator: replan_interval_s must be > 0");
  if (!(o.replan_time_limit_s >= 0.0)) throw std::invalid_argument("Navigator: replan_time_limit_s must be >= 0");
  if (!(o.blocked_replan_s > 0.0)) throw std::invalid_argument("Navigator: blocked_replan_s must be > 0");
  if (!(o.progress_timeout_s > 0.0)) throw std::invalid_argument("Navigator: progress_timeout_s must be > 0");
  if (!(o.progress_distance_m > 0.0)) throw std::invalid_argument("Navigator: progress_distance_m must be > 0");
  if (!(o.progress_angle > 0.0)) throw std::invalid_argument("Navigator: progress_angle must be > 0");
  if (!(o.replan_min_distance_m >= 0.0)) throw std::invalid_argument("Navigator: replan_min_distance_m must be >= 0");
  if (!(o.replan_min_gain_s >= 0.0)) throw std::invalid_argument("Navigator: replan_min_gain_s must be >= 0");
  if (o.max_recoveries < 0) throw std::invalid_argument("Navigator: max_recoveries must be >= 0");
  if (!(o.recovery_angle > 0.0)) throw std::invalid_argument("Navigator: recovery_angle must be > 0");
  if (!(o.stale_pose_s > 0.0)) throw std::invalid_argument("Navigator: stale_pose_s must be > 0");
  if (!(o.recovery_backup_m >= 0.0)) throw std::invalid_argument("Navigator: recovery_backup_m must be >= 0");
  if (!(o.recovery_backup_speed > 0.0)) throw std::invalid_argument("Navigator: recovery_backup_speed must be > 0");
}

const char* Navigator::stateName(State s) {
  switch (s) {
    case State::kIdle: return "idle";
    case State::kFollowing: return "following";
    case State::kRecovering: return "recovering";
    case State::kSucceeded: return "succeeded";
    case State::kAborted: return "aborted";
  }
  return "?";
}

OmplPlanner::Options Navigator::replannerOptions(const Options& o) {
  OmplPlanner::Options p = o.planner;
  if (o.replan_time_limit_s > 0.0) p.time_limit_s = o.replan_time_limit_s;
  return p;
}

LatticePlanner::Options Navigator::latticeOptions(const Options& o) {
  LatticePlanner::Options l = o.lattice;
  l.allow_unknown = o.planner.allow_unknown;
  return l;
}

Navigator::Plan Navigator::latticePlan(const Pose2D& goal, const Pose2D& pose, const Costmap& costmap) const {
  Plan p;
  LatticePlanner::Result r = lattice_.plan(costmap, pose, goal);
  p.ok = r.ok;
  p.reason = r.reason;
  p.timed_out = r.timed_out;
  p.from_lattice = r.ok;
  p.boxed_in = r.boxed_in;
  p.path = std::move(r.path);
  return p;
}

Navigator::Plan Navigator::planGoal(const Pose2D& goal, const Pose2D& pose, const Costmap& costmap,
                                    bool periodic) const {
  return planWith(goal, pose, costmap, periodic, periodic && on_lattice_path_);
}

Navigator::Plan Navigator::planWith(const Pose2D& goal, const Pose2D& pose, const Costmap& costmap, bool periodic,
                                    bool lattice_only) const {
  Plan p;
  if (lattice_only || options_.use_lattice_planner) return latticePlan(goal, pose, costmap);
  if (options_.use_grid_planner) {
    GridPlanner::Result r = grid_.plan(costmap, pose, goal);
    p.ok = r.ok;
    p.reason = r.reason;
    p.path = std::move(r.path);
    return p;
  }
  OmplPlanner::Result r = (periodic ? replanner_ : ompl_).plan(costmap, pose, goal);
  p.ok = r.ok;
  p.reason = r.reason;
  p.timed_out = r.timed_out && !r.ok;
  p.path = std::move(r.path);
  if (p.ok && !r.drivable && !r.from_guide && options_.lattice_fallback) {
    // OMPL's SE(2) path would turn the chair while it moves sideways: the
    // lattice's, which it can drive as planned, when there is one.
    Plan l = latticePlan(goal, pose, costmap);
    if (l.ok) return l;
  }
  if (p.ok || !r.timed_out) return p;
  if (options_.lattice_fallback) {
    Plan l = latticePlan(goal, pose, costmap);
    if (l.ok) return l;
    p.reason += "; the lattice planner: " + l.reason;
  }
  if (!options_.grid_fallback) return p;
  // OMPL ran out of time (a narrow passage, a long way round): the grid path,
  // which the controller's footprint check guards.
  GridPlanner::Result g = grid_.plan(costmap, pose, goal);
  if (!g.ok) return p;
  p.ok = true;
  p.timed_out = false;
  p.path = std::move(g.path);
  return p;
}

bool Navigator::plan(const Pose2D& pose, double now, const Costmap& costmap, std::string& reason, bool periodic) {
  last_plan_ = now;
  Plan p = planGoal(goal_, pose, costmap, periodic);
  last_plan_timed_out_ = p.timed_out;
  if (!p.ok) {
    reason = p.reason;
    return false;
  }
  if (periodic && keepCurrentPath(pose, p.path, costmap)) return true;
  on_lattice_path_ = p.from_lattice;
  controller_.setPath(std::move(p.path), p.from_lattice);
  return true;
}

bool Navigator::keepCurrentPath(const Pose2D& pose, const std::vector<Pose2D>& path, const Costmap& costmap) const {
  const std::vector<Pose2D>& current = controller_.path();
  if (!options_.keep_current_path || current.empty() || path.empty()) return false;
  const std::size_t from = controller_.progress();
  for (std::size_t i = from; i < current.size(); i += 4) {
    if (costmap.footprintInCollision(current[i])) return false;
  }
  if (costmap.footprintInCollision(current.back())) return false;
  const double v = options_.controller.desired_linear_velocity, w = options_.controller.max_angular_velocity;
  return DrivablePath::driveTime(path, 0, pose, v, w) + options_.replan_min_gain_s >
         DrivablePath::driveTime(current, from, pose, v, w);
}

void Navigator::dropPendingReplan() {
  if (pending_.valid()) dropped_.push_back(std::move(pending_));
}

bool Navigator::setGoal(const Pose2D& goal, const Pose2D& pose, double now, const Costmap& costmap,
                        std::string& reason) {
  return setGoal(goal, pose, now, planGoal(goal, pose, costmap), reason);
}

bool Navigator::setGoal(const Pose2D& goal, const Pose2D& pose, double now, const Plan& plan, std::string& reason) {
  dropPendingReplan();
  goal_ = goal;
  recoveries_ = 0;
  blocked_since_ = -1.0;
  progress_pose_ = pose;
  progress_time_ = now;
  best_yaw_error_ = 1e9;
  best_spot_error_ = 1e9;
  have_last_command_ = false;
  last_plan_ = now;
  last_plan_timed_out_ = plan.timed_out;
  if (!plan.ok) {
    controller_.clear();
    if (plan.boxed_in && options_.max_recoveries > 0) {
      beginRecovery(pose, now, "boxed in, recovering: " + plan.reason);
      reason = recovery_cause_;
      return true;
    }
    state_ = State::kAborted;
    reason_ = "goal rejected: " + plan.reason;
    reason = reason_;
    return false;
  }
  on_lattice_path_ = plan.from_lattice;
  controller_.setPath(plan.path, plan.from_lattice);
  state_ = State::kFollowing;
  reason_.clear();
  return true;
}

void Navigator::cancel() {
  dropPendingReplan();
  controller_.clear();
  state_ = State::kIdle;
  reason_.clear();
}

VelocityCommand Navigator::brake(const VelocityCommand& v, double dt) const {
  const auto& c = options_.controller;
  VelocityCommand out;
  const double dv = c.max_linear_acceleration * dt, dw = c.max_angular_acceleration * dt;
  out.linear = v.linear > 0 ? std::max(0.0, v.linear - dv) : std::min(0.0, v.linear + dv);
  out.angular = v.angular > 0 ? std::max(0.0, v.angular - dw) : std::min(0.0, v.angular + dw);
  return out;
}

Navigator::Output Navigator::abort(const std::string& why, const VelocityCommand& velocity, double dt) {
  dropPendingReplan();
  controller_.clear();
  state_ = State::kAborted;
  reason_ = why;
  Output out;
  out.state = state_;
  out.reason = why;
  out.command = brake(velocity, dt);
  return out;
}

void Navigator::beginRecovery(const Pose2D& pose, double now, const std::string& why) {
  ++recoveries_;
  state_ = State::kRecovering;
  recovery_cause_ = why;
  recovery_turned_ = 0.0;
  recovery_last_yaw_ = pose.theta;
  recovery_start_ = pose;
  recovery_phase_start_ = now;
  recovery_backing_ = options_.recovery_backup_m > 0.0;
  recovery_direction_ = 1.0;
}

Navigator::Output Navigator::startRecovery(const Pose2D& pose, double now, const VelocityCommand& velocity, double dt,
                                           const std::string& why) {
  if (recoveries_ >= options_.max_recoveries) {
    return abort("aborted after " + std::to_string(recoveries_) + " recoveries: " + why, velocity, dt);
  }
  dropPendingReplan();
  beginRecovery(pose, now, why);
  Output out;
  out.state = state_;
  out.reason = why;
  out.command = brake(velocity, dt);
  return out;
}

Navigator::Output Navigator::planFailed(const Pose2D& pose, double now, const VelocityCommand& velocity, double dt,
                                        const Costmap& costmap, const std::string& why) {
  // A goal that the growing map now shows in an obstacle: no recovery brings the chair there.
  if (costmap.footprintInCollision(goal_)) return abort("the goal is in an obstacle now: " + why, velocity, dt);
  if (last_plan_timed_out_ && !options_.recover_when_out_of_time) return abort("too hard to plan: " + why, velocity, dt);
  return startRecovery(pose, now, velocity, dt, why);
}

bool Navigator::madeProgress(const Pose2D& pose) {
  if (std::hypot(pose.x - progress_pose_.x, pose.y - progress_pose_.y) >= options_.progress_distance_m) return true;
  // A turn on the spot on the path: progress is turning nearer the heading
  // turned to (a new one counts too).
  if (controller_.turningOnTheSpot()) {
    const double target = controller_.spotTurnTarget();
    const double error = std::fabs(wheelchair_hw::normalizeAngle(target - pose.theta));
    if (std::fabs(wheelchair_hw::normalizeAngle(target - spot_target_)) > 1e-9 || best_spot_error_ > 1e8) {
      spot_target_ = target;
      best_spot_error_ = error;
      return true;
    }
    if (error > best_spot_error_ - options_.progress_angle) return false;
    best_spot_error_ = error;
    return true;
  }
  if (!controller_.rotatingToGoal()) return false;
  const double yaw_error = std::fabs(wheelchair_hw::normalizeAngle(goal_.theta - pose.theta));
  if (best_yaw_error_ > 1e8) best_yaw_error_ = yaw_error;
  if (yaw_error > best_yaw_error_ - options_.progress_angle) return false;
  best_yaw_error_ = yaw_error;
  return true;
}

Navigator::Output Navigator::update(const Pose2D& pose, double pose_stamp, const VelocityCommand& velocity, double now,
                                    double dt, const Costmap& costmap) {
  const bool open_loop = options_.open_loop_acceleration && have_last_command_;
  const Output out = step(pose, pose_stamp, open_loop ? last_command_ : velocity, now, dt, costmap);
  last_command_ = out.command;
  have_last_command_ = state_ == State::kFollowing || state_ == State::kRecovering;
  return out;
}

Navigator::Output Navigator::step(const Pose2D& pose, double pose_stamp, const VelocityCommand& velocity, double now,
                                  double dt, const Costmap& costmap) {
  // Dropped background replans that have finished are let go.
  dropped_.erase(std::remove_if(dropped_.begin(), dropped_.end(),
                                [](std::future<Plan>& f) {
                                  return f.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
                                }),
                 dropped_.end());
  Output out;
  out.state = state_;
  if (state_ == State::kIdle || state_ == State::kSucceeded || state_ == State::kAborted) {
    out.reason = reason_;
    out.command = brake(velocity, dt);
    return out;
  }
  if (!(now - pose_stamp <= options_.stale_pose_s) || !std::isfinite(pose.x) || !std::isfinite(pose.y)) {
    out.reason = "pose is stale or invalid: stopped";
    out.command = {};
    return out;
  }

  if (madeProgress(pose)) {
    progress_pose_ = pose;
    progress_time_ = now;
  }

  if (state_ == State::kRecovering) {
    out.reason = recovery_cause_;
    const auto& c = options_.controller;
    // First back away (a chair in a corner cannot turn), while the footprint
    // a little further back is clear.
    if (recovery_backing_) {
      const double backed = std::hypot(pose.x - recovery_start_.x, pose.y - recovery_start_.y);
      const double look = 0.1;
      const Pose2D behind{pose.x - look * std::cos(pose.theta), pose.y - look * std::sin(pose.theta), pose.theta};
      // A chair that does not move back (held, or wheels slipping) gives up
      // backing after twice the time it should take.
      const double backup_time = 2.0 * options_.recovery_backup_m / options_.recovery_backup_speed + 2.0;
      if (backed < options_.recovery_backup_m && !costmap.footprintInCollision(behind) &&
          now - recovery_phase_start_ < backup_time) {
        out.command = {std::max(-options_.recovery_backup_speed, velocity.linear - c.max_linear_acceleration * dt), 0.0};
        return out;
      }
      recovery_backing_ = false;
      recovery_phase_start_ = now;
      recovery_last_yaw_ = pose.theta;
      // Turn the way that is clear.
      recovery_direction_ = DrivablePath::turnFree(costmap, pose.x, pose.y, pose.theta, pose.theta + 0.1) ? 1.0 : -1.0;
      out.command = brake(velocity, dt);
      return out;
    }
    recovery_turned_ += std::fabs(wheelchair_hw::normalizeAngle(pose.theta - recovery_last_yaw_));
    recovery_last_yaw_ = pose.theta;
    const bool turn_blocked =
        !DrivablePath::turnFree(costmap, pose.x, pose.y, pose.theta, pose.theta + 0.1 * recovery_direction_);
    const double turn_time = 2.0 * options_.recovery_angle / c.max_angular_velocity + 2.0;
    if (recovery_turned_ < options_.recovery_angle && !turn_blocked && now - recovery_phase_start_ < turn_time) {
      const double w = std::min(c.max_angular_velocity, std::fabs(velocity.angular) + c.max_angular_acceleration * dt);
      out.command = {0.0, recovery_direction_ * w};
      return out;
    }
    // Turned (or cannot turn): try again from here.
    std::string why;
    progress_pose_ = pose;
    progress_time_ = now;
    best_yaw_error_ = 1e9;
    best_spot_error_ = 1e9;
    blocked_since_ = -1.0;
    if (!plan(pose, now, costmap, why)) return planFailed(pose, now, velocity, dt, costmap, why);
    state_ = State::kFollowing;
  }

  if (now - progress_time_ > options_.progress_timeout_s) {
    return startRecovery(pose, now, velocity, dt,
                         "no progress for " + std::to_string(static_cast<int>(options_.progress_timeout_s)) + " s");
  }
  // A periodic replan that runs out of time keeps the current path (the
  // controller still checks it against the costmap); one that finds the goal
  // unreachable or in an obstacle starts a recovery.
  const double to_goal = std::hypot(goal_.x - pose.x, goal_.y - pose.y);
  if (pending_.valid()) {
    if (pending_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
      Plan p = pending_.get();
      last_plan_timed_out_ = p.timed_out;
      if (p.ok && !keepCurrentPath(pose, p.path, costmap)) {
        on_lattice_path_ = p.from_lattice;
        controller_.setPath(std::move(p.path), p.from_lattice);
      } else if (!p.ok && !p.timed_out) {
        return planFailed(pose, now, velocity, dt, costmap, p.reason);
      }
    }
  } else if (now - last_plan_ >= options_.replan_interval_s && to_goal > options_.replan_min_distance_m &&
             !controller_.rotatingToGoal() && !controller_.turningOnTheSpot()) {
    if (options_.background_replans) {
      last_plan_ = now;
      auto copy = std::make_shared<const Costmap>(costmap);
      const Pose2D from = pose, to = goal_;
      const bool lattice_only = on_lattice_path_;
      pending_ = std::async(std::launch::async,
                            [this, copy, from, to, lattice_only] { return planWith(to, from, *copy, true, lattice_only); });
    } else {
      std::string why;
      if (!plan(pose, now, costmap, why, true) && !last_plan_timed_out_) {
        return planFailed(pose, now, velocity, dt, costmap, why);
      }
    }
  }

  PurePursuitController::Output c = controller_.compute(pose, velocity, dt, &costmap);
  out.command = c.command;
  switch (c.status) {
    case PurePursuitController::Status::kGoalReached:
      dropPendingReplan();
      state_ = State::kSucceeded;
      controller_.clear();
      break;
    case PurePursuitController::Status::kBlocked:
      if (blocked_since_ < 0.0) blocked_since_ = now;
      if (now - blocked_since_ >= options_.blocked_replan_s) {
        blocked_since_ = -1.0;
        std::string why;
        if (!plan(pose, now, costmap, why)) return planFailed(pose, now, velocity, dt, costmap, why);
      }
      out.reason = c.reason;
      break;
    case PurePursuitController::Status::kNoPath:
      return startRecovery(pose, now, velocity, dt, "the controller has no path");
    default:
      blocked_since_ = -1.0;
      break;
  }
  out.state = state_;
  return out;
}

}  // namespace wheelchair_nav
