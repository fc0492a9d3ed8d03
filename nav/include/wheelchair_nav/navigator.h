#pragma once

#include <future>
#include <memory>
#include <string>
#include <vector>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/velocity_command.h"
#include "wheelchair_nav/costmap.h"
#include "wheelchair_nav/grid_planner.h"
#include "wheelchair_nav/lattice_planner.h"
#include "wheelchair_nav/ompl_planner.h"
#include "wheelchair_nav/pure_pursuit_controller.h"

namespace wheelchair_nav {

// One goal at a time, as move_base does it: plan (OMPL, or the grid planner),
// follow with the controller, replan now and then and when blocked; when no
// progress is made, recover by backing away and turning on the spot (at most
// max_recoveries times), then abort with the reason. A stale pose stops the chair.
class Navigator {
 public:
  enum class State { kIdle, kFollowing, kRecovering, kSucceeded, kAborted };

  struct Options {
    PurePursuitController::Options controller;
    OmplPlanner::Options planner;
    bool use_grid_planner = false;  // the grid A* instead of OMPL
    bool use_lattice_planner = false;  // the lattice planner instead of OMPL (before use_grid_planner)
    GridPlanner::Options grid;
    // When OMPL runs out of time, follow the grid planner's path instead
    // (guarded by the controller's footprint check). Off: in Freiburg 079 it
    // led the chair into spots it could not leave more often than it helped.
    bool grid_fallback = false;
    // When OMPL runs out of time, or its path is not one the chair can drive
    // as planned (OmplPlanner::Result::drivable), the lattice planner's path
    // (straight runs and turns on the spot, the footprint checked all along):
    // a narrow door that the chair must turn into is where OMPL runs out of
    // time. A goal followed on such a path is replanned with the lattice
    // planner too.
    bool lattice_fallback = true;
    LatticePlanner::Options lattice;
    double replan_interval_s = 5.0;
    // OMPL's time limit for those periodic replans (s; 0: planner.time_limit_s).
    // One that runs out of time keeps the current path.
    double replan_time_limit_s = 0.0;
    // Periodic replans on a thread of their own, on a copy of the costmap,
    // while the chair follows its current path; a later update() takes the
    // result. For a control loop in real time (the MoveBase nodelet), where a
    // replan must not hold up the commands. Off, they run inside update(), in
    // step with a lockstep simulation.
    bool background_replans = false;
    // No periodic replans this near the goal: a new path there only moves
    // the last few centimetres about.
    double replan_min_distance_m = 1.0;
    // A periodic replan's path replaces the current one only when the rest of
    // the current one is no longer clear, or the new one is quicker to drive
    // by replan_min_gain_s (DrivablePath::driveTime): a lattice path from
    // where the chair is now often starts with turns the current one had
    // behind it. Off: every periodic replan's path is taken.
    bool keep_current_path = false;
    double replan_min_gain_s = 2.0;
    double blocked_replan_s = 1.0;    // blocked this long: replan
    // No progress in this long: recover. Progress is moving progress_distance_m
    // from where the chair was when it last made progress, or, at the goal's
    // position, turning progress_angle nearer its heading. Swinging to and fro
    // (or a pose jumping about) is not progress.
    double progress_timeout_s = 15.0;
    double progress_distance_m = 0.25;
    double progress_angle = 0.3;  // rad
    // Accelerate from the last command instead of the measured velocity (as
    // velocity_smoother's open-loop mode does): measured velocity comes late,
    // and limiting against it keeps the chair below its speed.
    bool open_loop_acceleration = true;
    int max_recoveries = 2;
    // A replan that runs out of its planner's time (or expansions) while the
    // path is blocked starts a recovery; false: the goal is aborted at once
    // as too hard (an explorer then tries another frontier instead of
    // waiting out a recovery that cannot make the search any easier).
    bool recover_when_out_of_time = true;
    // A recovery backs away first (while the footprint behind is clear), then
    // turns on the spot the way that is clear.
    double recovery_backup_m = 0.3;
    double recovery_backup_speed = 0.1;  // m/s
    double recovery_angle = 2.0 * M_PI;  // turned on the spot per recovery (rad)
    double stale_pose_s = 0.5;           // an older pose stops the chair
  };

  struct Output {
    wheelchair_hw::VelocityCommand command;
    State state = State::kIdle;
    std::string reason;  // with kAborted (and a stale pose)
  };

  // Throws std::invalid_argument naming a bad option.
  Navigator() : Navigator(Options()) {}
  explicit Navigator(Options options);
  // Background replans refer to this navigator: it stays where it is.
  Navigator(const Navigator&) = delete;
  Navigator& operator=(const Navigator&) = delete;

  // A plan to `goal` (with the lattice or grid fallback when OMPL runs out of time): what
  // setGoal() starts from. Const and touches no state, so it may run on
  // another thread while update() drives the current goal.
  struct Plan {
    bool ok = false;
    std::string reason;
    bool timed_out = false;  // OMPL found nothing in time (no grid fallback either)
    bool from_lattice = false;  // the lattice planner's path
    bool boxed_in = false;      // failed for where the chair stands, not for the goal (LatticePlanner::Result)
    std::vector<wheelchair_hw::Pose2D> path;
  };
  Plan planGoal(const wheelchair_hw::Pose2D& goal, const wheelchair_hw::Pose2D& pose, const Costmap& costmap,
                bool periodic = false) const;
  // Plans to `goal`; false with a reason (goal in an obstacle, off the map,
  // unreachable, ...) and the state stays or becomes kAborted. A plan that
  // failed because the chair is boxed in where it stands starts a recovery
  // instead (true, state kRecovering, `reason` says why): the goal is not to
  // blame, and after max_recoveries it is aborted as any other.
  bool setGoal(const wheelchair_hw::Pose2D& goal, const wheelchair_hw::Pose2D& pose, double now,
               const Costmap& costmap, std::string& reason);
  // setGoal() with a plan made beforehand by planGoal().
  bool setGoal(const wheelchair_hw::Pose2D& goal, const wheelchair_hw::Pose2D& pose, double now, const Plan& plan,
               std::string& reason);
  void cancel();
  // Whether a background replan is running.
  bool replanning() const { return pending_.valid(); }

  // One control step. pose_stamp: when the pose was measured (same clock as now).
  Output update(const wheelchair_hw::Pose2D& pose, double pose_stamp, const wheelchair_hw::VelocityCommand& velocity,
                double now, double dt, const Costmap& costmap);

  State state() const { return state_; }
  // The current path is the lattice planner's (its fallback).
  bool onLatticePath() const { return on_lattice_path_; }
  const std::string& reason() const { return reason_; }
  int recoveries() const { return recoveries_; }
  const std::vector<wheelchair_hw::Pose2D>& path() const { return controller_.path(); }
  const wheelchair_hw::Pose2D& goal() const { return goal_; }
  const Options& options() const { return options_; }
  static const char* stateName(State s);

 private:
  // periodic: a replan while following (replanner_'s time limit).
  bool plan(const wheelchair_hw::Pose2D& pose, double now, const Costmap& costmap, std::string& reason, bool periodic = false);
  static OmplPlanner::Options replannerOptions(const Options& o);
  static LatticePlanner::Options latticeOptions(const Options& o);
  Plan latticePlan(const wheelchair_hw::Pose2D& goal, const wheelchair_hw::Pose2D& pose, const Costmap& costmap) const;
  // planGoal(); lattice_only: the lattice planner alone (a replan of a lattice path).
  Plan planWith(const wheelchair_hw::Pose2D& goal, const wheelchair_hw::Pose2D& pose, const Costmap& costmap,
                bool periodic, bool lattice_only) const;
  Output step(const wheelchair_hw::Pose2D& pose, double pose_stamp, const wheelchair_hw::VelocityCommand& velocity,
              double now, double dt, const Costmap& costmap);
  bool madeProgress(const wheelchair_hw::Pose2D& pose);
  // A periodic replan's `path` is not worth taking over the current one (keep_current_path).
  bool keepCurrentPath(const wheelchair_hw::Pose2D& pose, const std::vector<wheelchair_hw::Pose2D>& path,
                       const Costmap& costmap) const;
  // Leaves a background replan to finish on its own; its result is not used.
  void dropPendingReplan();
  Output abort(const std::string& why, const wheelchair_hw::VelocityCommand& velocity, double dt);
  // The recovery's state, counted as one of max_recoveries.
  void beginRecovery(const wheelchair_hw::Pose2D& pose, double now, const std::string& why);
  Output startRecovery(const wheelchair_hw::Pose2D& pose, double now, const wheelchair_hw::VelocityCommand& velocity,
                       double dt, const std::string& why);
  // A replan failed: abort when the goal itself is in an obstacle now (or, without
  // recover_when_out_of_time, when the planner ran out of time), else recover.
  Output planFailed(const wheelchair_hw::Pose2D& pose, double now, const wheelchair_hw::VelocityCommand& velocity,
                    double dt, const Costmap& costmap, const std::string& why);
  wheelchair_hw::VelocityCommand brake(const wheelchair_hw::VelocityCommand& velocity, double dt) const;

  Options options_;
  PurePursuitController controller_;
  OmplPlanner ompl_;
  OmplPlanner replanner_;  // ompl_ with replan_time_limit_s
  GridPlanner grid_;
  LatticePlanner lattice_;
  bool on_lattice_path_ = false;  // the current path is the lattice planner's
  State state_ = State::kIdle;
  std::string reason_;
  wheelchair_hw::Pose2D goal_;
  double last_plan_ = 0.0;
  bool last_plan_timed_out_ = false;  // OMPL found nothing within its time limit
  double blocked_since_ = -1.0;
  wheelchair_hw::Pose2D progress_pose_;
  double progress_time_ = 0.0;
  double best_yaw_error_ = 1e9;  // at the goal's position
  double spot_target_ = 0.0;     // of the controller's turn on the spot
  double best_spot_error_ = 1e9;
  wheelchair_hw::VelocityCommand last_command_;
  bool have_last_command_ = false;
  int recoveries_ = 0;
  double recovery_turned_ = 0.0;  // rad turned in this recovery
  wheelchair_hw::Pose2D recovery_start_;
  double recovery_phase_start_ = 0.0;  // when backing, or turning, began
  bool recovery_backing_ = false;
  double recovery_direction_ = 1.0;  // +1 counter-clockwise
  double recovery_last_yaw_ = 0.0;
  std::string recovery_cause_;
  // Background replans (last, so that they are waited for before the rest goes).
  std::future<Plan> pending_;
  std::vector<std::future<Plan>> dropped_;
};

}  // namespace wheelchair_nav
