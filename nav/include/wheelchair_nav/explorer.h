#pragma once

#include <string>
#include <vector>

#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_hw/pose2d.h"
#include "wheelchair_nav/costmap.h"
#include "wheelchair_nav/frontier_blacklist.h"
#include "wheelchair_nav/frontier_search.h"
#include "wheelchair_nav/grid_planner.h"
#include "wheelchair_nav/navigator.h"
#include "wheelchair_nav/view_gain.h"

namespace wheelchair_nav {

// Frontier exploration as explore_lite does it: every few seconds the best
// frontier of the SLAM map (potential_scale * distance - gain_scale * size)
// that is not blacklisted becomes the goal; a goal the navigator aborts, or
// one not approached for progress_timeout_s, is blacklisted, and so is a
// reached one (should its frontier remain, going there again would not help). Done when no
// frontier is left (or at the time limit). The goal is a pose the footprint
// fits in, backed off from the frontier into known free space, facing it.
class Explorer {
 public:
  struct Options {
    FrontierSearch::Options frontiers;
    FrontierBlacklist::Options blacklist;
    double progress_timeout_s = 30.0;
    double progress_distance_m = 0.1;  // approaching by this much counts as progress
    double reselect_interval_s = 3.0;
    double same_goal_m = 0.5;          // a new best frontier this close to the old one keeps the goal
    // Another frontier replaces the goal's only when its cost is lower by this
    // much (0: as explore_lite, the best frontier always wins). 1.0 did not raise
    // the coverage of Freiburg 079 or Intel in single runs (docs/nav_results.md).
    double switch_margin = 0.0;
    // When every frontier left is blacklisted, the blacklist is cleared and they
    // are tried again (the map has grown since), at most this many times.
    int blacklist_retries = 2;
    double time_limit_s = 0.0;         // 0: none
    double max_backoff_m = 2.0;        // how far a goal may sit from its frontier
    // Goals only where the chair's centre can get to from where it is: known
    // free costmap cells below the inscribed cost, connected to the chair's
    // (the grid planner's rules). A frontier seen under furniture or in a
    // pocket too narrow to enter is then passed over without a failed plan.
    bool reachable_goals = false;
    // A frontier's distance in its cost is the length of that way to its goal
    // instead of the straight line to the frontier (with reachable_goals).
    bool goal_path_distance = false;
    // Next best view: a frontier's cost also takes off this much per m2 of
    // unknown space its goal pose shows the LiDARs (`view`), so that the goals
    // are poses that look into what is left, a room's corners beside its door
    // say; and a goal is kept while its frontier is there (switch_margin
    // unused). 0: off, explore_lite's choice by frontier size alone.
    double view_gain_scale = 0.0;
    ViewGain::Options view;
  };

  struct Decision {
    enum class Kind { kKeep, kNewGoal, kDone };
    Kind kind = Kind::kKeep;
    wheelchair_hw::Pose2D goal;
    std::string reason;  // with kDone, and why a goal was dropped
    std::size_t frontiers = 0;
  };

  // Throws std::invalid_argument naming a bad option.
  Explorer() : Explorer(Options()) {}
  explicit Explorer(Options options);

  // Call every control step; `navigator` is the state of the goal last given.
  Decision update(const wheelchair_hw::OccupancyGrid& map, const Costmap& costmap, const wheelchair_hw::Pose2D& pose,
                  double now, Navigator::State navigator);

  const FrontierBlacklist& blacklist() const { return blacklist_; }
  bool done() const { return done_; }
  const Options& options() const { return options_; }

  // The goal for a frontier: false when no pose near it fits the footprint.
  // With `reach` (GridPlanner::costsFrom the chair), only a pose in a cell it
  // reaches; `distance` is then its value there.
  bool goalFor(const FrontierSearch::Frontier& frontier, const Costmap& costmap, const wheelchair_hw::Pose2D& robot,
               wheelchair_hw::Pose2D& goal, const std::vector<double>* reach = nullptr, double* distance = nullptr) const;

  // The ways from the chair's position through the costmap (reachable_goals):
  // from its cell, or when that is blocked (the chair close to a wall) the
  // least costly open cell under its footprint's circumscribed circle.
  std::vector<double> reachFrom(const Costmap& costmap, const wheelchair_hw::Pose2D& robot) const;

 private:
  void dropGoal(const std::string& why);
  struct Choice {
    const FrontierSearch::Frontier* frontier = nullptr;
    wheelchair_hw::Pose2D goal;
    double cost = 0.0;
  };
  // The lowest-cost frontier with a goal, its cost less its goal's view gain.
  Choice bestByView(const std::vector<FrontierSearch::Frontier>& frontiers, const wheelchair_hw::OccupancyGrid& map,
                    const Costmap& costmap, const wheelchair_hw::Pose2D& robot, const std::vector<double>* reach) const;
  // A frontier's cost by the way to its goal (goal_path_distance).
  double goalCost(const FrontierSearch::Frontier& f, double way) const;
  // The lowest-cost frontier with a goal, by goalCost().
  Choice bestByGoalPath(const std::vector<FrontierSearch::Frontier>& frontiers, const Costmap& costmap,
                        const wheelchair_hw::Pose2D& robot, const std::vector<double>& reach) const;

  Options options_;
  FrontierSearch search_;
  GridPlanner reach_;  // Dijkstra for reachFrom()
  FrontierBlacklist blacklist_;
  ViewGain view_;
  bool started_ = false;
  double start_time_ = 0.0;
  double last_select_ = -1e300;
  bool has_goal_ = false;
  wheelchair_hw::Point2D target_;  // the frontier point aimed at (blacklisted on failure)
  wheelchair_hw::Pose2D goal_;
  double best_distance_ = 0.0;
  double last_progress_ = 0.0;
  bool done_ = false;
  int retries_ = 0;
  std::string last_drop_;
};

}  // namespace wheelchair_nav
