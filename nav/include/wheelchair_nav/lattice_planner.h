#pragma once

#include <string>
#include <vector>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_nav/costmap.h"

namespace wheelchair_nav {

// A planner for a chair that drives along its heading, backs up and turns on
// the spot: A* over (cell, one of 32 headings) with the footprint checked in
// every state and swept through every turn, guided by the grid distance to
// the goal. Its path is straight runs with the heading along them (forwards
// or backwards) and turns on the spot between them (consecutive poses at one
// position), which is what gets a long chair through a door it must turn
// into, or out of a dead end. Deterministic.
class LatticePlanner {
 public:
  struct Options {
    // As GridPlanner: a step costs its length times (1 + cost_weight * cost / 252).
    double cost_weight = 3.0;
    bool allow_unknown = true;
    int unknown_cost = 128;
    // Cost of turning on the spot (m per rad): the chair turns at 0.3 rad/s
    // and drives at 0.4 m/s.
    double rotation_cost_m = 0.5;
    // Backing up, at this many times the cost of driving forwards (its
    // LiDARs look ahead): what gets the chair out of a dead end or off a wall
    // it is too close to to turn.
    bool allow_reverse = true;
    double reverse_cost_factor = 3.0;
    double time_limit_s = 0.5;
    // A budget of lattice states taken off the open list (0: none). Unlike the
    // time limit it gives the same path on any machine and under any load
    // (a simulation that must be repeatable sets it and a generous time limit).
    int max_expansions = 0;
    // The path keeps the footprint this far from obstacles (a controller
    // follows it within a few centimetres); where no path does, one keeping it
    // at the turns only, then one without (the three searches share the time).
    double clearance_m = 0.04;
    // Weighted A*: the heuristic times this (1: the cheapest path on the lattice).
    double heuristic_weight = 1.5;
    // A chair that cannot turn where it stands may first drive straight ahead this far.
    double max_straight_start_m = 1.5;
    // Runs of the lattice path are merged into straight segments this long at most.
    double max_segment_m = 4.0;
    // Turns between segments larger than this are made on the spot (the path
    // holds them as poses at one position); smaller ones are left to the controller.
    double spot_turn_rad = 0.2;
    double waypoint_spacing_m = 0.05;
  };

  struct Result {
    bool ok = false;
    std::string reason;  // why not, when !ok
    // Map frame, start to goal; a turn on the spot is a run of poses at one position.
    std::vector<wheelchair_hw::Pose2D> path;
    double length_m = 0.0;
    int expanded = 0;  // lattice states taken off the open list
    bool timed_out = false;  // the time or the expansions ran out
    // The trouble is the start, not the goal: the chair cannot turn where it
    // stands nor after driving straight, or all it can get to is a pocket of
    // under 2 m2 (a chair wedged in a doorway on the costmap, say).
    bool boxed_in = false;
    double time_s = 0.0;
  };

  // Throws std::invalid_argument naming a bad option.
  LatticePlanner() : LatticePlanner(Options()) {}
  explicit LatticePlanner(Options options);

  // Never throws for bad poses: they give !ok with a reason.
  Result plan(const Costmap& costmap, const wheelchair_hw::Pose2D& start, const wheelchair_hw::Pose2D& goal) const;

  const Options& options() const { return options_; }

 private:
  struct Prepared;  // what plan() checked and computed once for its searches (the heuristic)
  // One A* search keeping the margins (m) at turns and on moves, until
  // `deadline` (t0: when plan() began) or after `max_expanded` states (0: no limit).
  Result search(const Costmap& costmap, const wheelchair_hw::Pose2D& start, const wheelchair_hw::Pose2D& goal,
                const Prepared& prepared, double turn_margin, double move_margin, double t0, double deadline,
                int max_expanded) const;

  Options options_;
};

}  // namespace wheelchair_nav
