// The Navigator on the simulated chair: reaches a goal through a door with the
// OMPL planner (and with the grid planner), rejects goals in walls and behind
// a closed wall with a reason, recovers at most twice and then aborts when a
// person blocks the only door for good, recovers instead of rejecting a goal
// when the chair is boxed in, and stops on a stale pose.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <random>
#include <memory>
#include <thread>
#include <chrono>

#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_nav/navigator.h"
#include "wheelchair_sim/grid_world.h"
#include "wheelchair_sim/odometry_noise.h"
#include "wheelchair_sim/simulation.h"

namespace wheelchair_nav {
namespace {

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;

OccupancyGrid room(double door) {
  OccupancyGrid g(240, 160, 0.05, 0.0, 0.0, OccupancyGrid::kFree);
  for (int x = 0; x < 240; ++x) {
    for (int y = 0; y < 160; ++y) {
      const bool border = x < 2 || y < 2 || x >= 238 || y >= 158;
      const bool wall = x >= 119 && x <= 121 && std::fabs((y + 0.5) * 0.05 - 4.0) >= 0.5 * door;
      if (border || wall) g.set(x, y, OccupancyGrid::kOccupied);
    }
  }
  return g;
}

struct Outcome {
  Navigator::State state = Navigator::State::kIdle;
  std::string reason;
  double time_s = 0.0;
  Pose2D end;
  int collisions = 0;
  int recoveries = 0;
};

// velocity_delay_steps: the measured velocity reaches the navigator this many
// control steps late, and with velocity_noise (m/s, rad/s: uniform, seeded)
// on it, as wheel odometry does through ROS.
Outcome navigate(const OccupancyGrid& map, Costmap& costmap, Navigator& nav, const Pose2D& start, const Pose2D& goal,
                 double limit_s, const std::function<void(double, Costmap&)>& during = {}, int velocity_delay_steps = 0,
                 double velocity_noise = 0.0) {
  auto world = std::make_shared<wheelchair_sim::GridWorld>("room", map);
  wheelchair_sim::Simulation::Options so;
  so.start = start;
  wheelchair_sim::Simulation sim(world, wheelchair_hw::WheelchairModel(), {}, wheelchair_sim::OdometryNoise::create("none"), so);
  Outcome o;
  std::string reason;
  if (!nav.setGoal(goal, start, 0.0, costmap, reason)) {
    o.state = nav.state();
    o.reason = reason;
    return o;
  }
  const double dt = 0.05;
  double t = 0.0;
  std::deque<wheelchair_hw::VelocityCommand> measured;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> noise(-velocity_noise, velocity_noise);
  for (; t < limit_s; t += dt) {
    if (during) during(t, costmap);
    measured.push_back({sim.velocity().linear + noise(random), sim.velocity().angular + noise(random)});
    while (static_cast<int>(measured.size()) > velocity_delay_steps + 1) measured.pop_front();
    const Navigator::Output out = nav.update(sim.groundTruth(), t, measured.front(), t, dt, costmap);
    if (out.state == Navigator::State::kSucceeded || out.state == Navigator::State::kAborted) {
      o.reason = out.reason;
      break;
    }
    for (int i = 0; i < 5; ++i) sim.step(out.command);
  }
  o.state = nav.state();
  o.time_s = t;
  o.end = sim.groundTruth();
  o.collisions = sim.collisions();
  o.recoveries = nav.recoveries();
  return o;
}

TEST(Navigator, ReachesAGoalThroughTheDoor) {
  for (bool grid : {false, true}) {
    const OccupancyGrid map = room(1.4);
    Costmap costmap(map);
    Navigator::Options o;
    o.use_grid_planner = grid;
    Navigator nav(o);
    const Pose2D goal{10.0, 6.0, M_PI / 2};
    const Outcome r = navigate(map, costmap, nav, {2.0, 2.0, 0.0}, goal, 120.0);
    EXPECT_EQ(r.state, Navigator::State::kSucceeded) << (grid ? "grid: " : "ompl: ") << r.reason;
    EXPECT_EQ(r.collisions, 0);
    EXPECT_LT(std::hypot(r.end.x - goal.x, r.end.y - goal.y), 0.25);
    EXPECT_EQ(r.recoveries, 0);
  }
}

TEST(Navigator, BackgroundReplansLeaveTheControlLoopRunning) {
  const OccupancyGrid map = room(1.4);
  Costmap costmap(map);
  Navigator::Options o;
  o.background_replans = true;
  o.replan_interval_s = 2.0;
  o.replan_time_limit_s = 0.2;
  o.planner.refine_time_s = 1.0;  // each replan takes its whole time limit (wall)
  o.keep_current_path = false;    // every replan's path is taken
  Navigator nav(o);
  int steps_while_replanning = 0, replans = 0, paths_taken = 0;
  bool was_replanning = false;
  std::vector<Pose2D> path_before;
  const Outcome r = navigate(map, costmap, nav, {2.0, 2.0, 0.0}, {10.0, 6.0, M_PI / 2}, 120.0, [&](double, Costmap&) {
    // The lockstep loop stands for a real-time one: 2 ms of wall time a step.
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    const bool now = nav.replanning();
    if (now && !was_replanning) {
      ++replans;
      path_before = nav.path();
    }
    if (!now && was_replanning && nav.state() == Navigator::State::kFollowing && nav.path().size() > 1 &&
        (nav.path().size() != path_before.size() || nav.path().front().x != path_before.front().x)) {
      ++paths_taken;
    }
    steps_while_replanning += now ? 1 : 0;
    was_replanning = now;
  });
  EXPECT_EQ(r.state, Navigator::State::kSucceeded) << r.reason;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(replans, 2);
  EXPECT_GE(paths_taken, 1);
  // Each replan takes 0.2 s of wall time, 100 steps of this loop: the chair is
  // driven all the while.
  EXPECT_GT(steps_while_replanning, 20 * replans);
}

TEST(Navigator, FallsBackToTheGridPathWhenOmplRunsOutOfTime) {
  const OccupancyGrid map = room(1.4);
  Costmap costmap(map);
  Navigator::Options o;
  o.planner.time_limit_s = 1e-4;  // OMPL cannot finish
  o.planner.guide_fallback = false;  // the planner's own fallback: see OmplPlanner's tests
  o.lattice_fallback = false;        // the next test
  std::string reason;
  EXPECT_FALSE(Navigator(o).setGoal({10.0, 6.0, 0.0}, {2.0, 2.0, 0.0}, 0.0, costmap, reason));
  EXPECT_NE(reason.find("no path found within"), std::string::npos) << reason;
  o.grid_fallback = true;
  Navigator nav(o);
  const Outcome r = navigate(map, costmap, nav, {2.0, 2.0, 0.0}, {10.0, 6.0, M_PI / 2}, 120.0);
  EXPECT_EQ(r.state, Navigator::State::kSucceeded) << r.reason;
  EXPECT_EQ(r.collisions, 0);
}

TEST(Navigator, FallsBackToTheLatticePathWhenOmplRunsOutOfTime) {
  const OccupancyGrid map = room(1.4);
  Costmap costmap(map);
  Navigator::Options o;
  o.planner.time_limit_s = 1e-4;  // OMPL cannot finish
  o.planner.guide_fallback = false;
  o.replan_interval_s = 2.0;      // the replans on the way are the lattice planner's too
  Navigator nav(o);
  std::string reason;
  const Pose2D start{2.0, 2.0, 0.0}, goal{10.0, 6.0, M_PI / 2};
  ASSERT_TRUE(nav.setGoal(goal, start, 0.0, costmap, reason)) << reason;
  EXPECT_TRUE(nav.onLatticePath());
  const Outcome r = navigate(map, costmap, nav, start, goal, 120.0);
  EXPECT_EQ(r.state, Navigator::State::kSucceeded) << r.reason;
  EXPECT_TRUE(nav.onLatticePath());
  EXPECT_EQ(r.recoveries, 0);
  EXPECT_EQ(r.collisions, 0);
}

TEST(Navigator, AbortsWithoutRecoveringWhenTheGoalTurnsOutToBeInAnObstacle) {
  // As an exploration goal at the edge of the map may: 3 s in, an obstacle
  // shows up where the goal is; the next replan aborts the goal.
  const OccupancyGrid map = room(1.4);
  Costmap costmap(map);
  Navigator::Options o;
  o.replan_interval_s = 2.0;
  Navigator nav(o);
  const Pose2D goal{10.0, 6.0, M_PI / 2};
  bool marked = false;
  const Outcome r = navigate(map, costmap, nav, {2.0, 2.0, 0.0}, goal, 60.0, [&](double t, Costmap& c) {
    if (t < 3.0 || marked) return;
    marked = true;
    c.markPoints({{goal.x, goal.y}, {goal.x + 0.05, goal.y}, {goal.x, goal.y + 0.05}});
  });
  EXPECT_EQ(r.state, Navigator::State::kAborted);
  EXPECT_NE(r.reason.find("the goal is in an obstacle now"), std::string::npos) << r.reason;
  EXPECT_EQ(r.recoveries, 0);
  EXPECT_LT(r.time_s, 3.0 + o.replan_interval_s + 0.5);
}

TEST(Navigator, APeriodicReplanThatRunsOutOfTimeKeepsThePath) {
  // Every replan while following times out (the goal plan does not): the
  // chair keeps its path to the goal instead of starting recoveries.
  const OccupancyGrid map = room(1.4);
  Costmap costmap(map);
  Navigator::Options o;
  o.replan_time_limit_s = 1e-4;
  o.replan_interval_s = 2.0;
  Navigator nav(o);
  const Pose2D goal{10.0, 6.0, M_PI / 2};
  const Outcome r = navigate(map, costmap, nav, {2.0, 2.0, 0.0}, goal, 120.0);
  EXPECT_EQ(r.state, Navigator::State::kSucceeded) << r.reason;
  EXPECT_GT(r.time_s, 3.0 * o.replan_interval_s);  // so several replans failed on the way
  EXPECT_EQ(r.recoveries, 0);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_THROW(Navigator([] {
                 Navigator::Options bad;
                 bad.replan_time_limit_s = -1.0;
                 return bad;
               }()),
               std::invalid_argument);
}

bool samePath(const std::vector<Pose2D>& a, const std::vector<Pose2D>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].theta != b[i].theta) return false;
  }
  return true;
}

// Lattice paths, replanned every 2 s: a replan not quicker to drive by
// replan_min_gain_s leaves the path as it is; one that finds the rest of the
// path blocked replaces it.
TEST(Navigator, APeriodicReplanKeepsThePathUnlessItIsQuickerOrThePathIsBlocked) {
  const OccupancyGrid map = room(1.4);
  const Pose2D start{2.0, 2.0, 0.0}, goal{10.0, 6.0, M_PI / 2};
  for (bool keep : {true, false}) {
    Costmap costmap(map);
    Navigator::Options o;
    o.use_lattice_planner = true;
    o.replan_interval_s = 2.0;
    o.keep_current_path = keep;
    o.replan_min_gain_s = 10.0;
    Navigator nav(o);
    std::vector<Pose2D> first, second, third;
    wheelchair_hw::Point2D obstacle{};
    const Outcome r = navigate(map, costmap, nav, start, goal, 120.0, [&](double t, Costmap& c) {
      if (std::fabs(t - 1.0) < 1e-6) first = nav.path();
      if (std::fabs(t - 2.5) < 1e-6) {
        second = nav.path();
        if (!keep) return;
        // An obstacle on the rest of the path, 3 m on from the chair.
        const std::vector<Pose2D>& path = nav.path();
        double along = 0.0;
        for (std::size_t i = 1; i < path.size() && along < 3.0; ++i) {
          along += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
          obstacle = {path[i].x, path[i].y};
        }
        c.markPoints({obstacle, {obstacle.x + 0.05, obstacle.y}, {obstacle.x, obstacle.y + 0.05}});
      }
      if (std::fabs(t - 4.5) < 1e-6) third = nav.path();
    });
    EXPECT_EQ(r.state, Navigator::State::kSucceeded) << r.reason;
    EXPECT_EQ(r.collisions, 0);
    ASSERT_FALSE(first.empty());
    if (keep) {
      EXPECT_TRUE(samePath(second, first));  // the replan at 2 s was not 10 s quicker
      // The replan at 4 s found the obstacle on the path: a new path, clear of it.
      ASSERT_FALSE(third.empty());
      EXPECT_FALSE(samePath(third, first));
      for (const Pose2D& p : third) EXPECT_FALSE(costmap.footprintInCollision(p)) << p.x << ", " << p.y;
    } else {
      EXPECT_FALSE(samePath(second, first));  // every replan's path is taken
    }
  }
  EXPECT_THROW(Navigator([] {
                 Navigator::Options bad;
                 bad.replan_min_gain_s = -1.0;
                 return bad;
               }()),
               std::invalid_argument);
}

// The small room (20 x 8 m inside); the chair starts in its north-east corner,
// too close to the walls to turn on the spot, facing every way in turn.
TEST(Navigator, LeavesACornerWhateverWayItFaces) {
  OccupancyGrid g(424, 168, 0.05, -10.6, -4.2, OccupancyGrid::kFree);
  for (int cy = 0; cy < g.height(); ++cy) {
    for (int cx = 0; cx < g.width(); ++cx) {
      if (std::fabs(g.centreX(cx)) >= 10.0 || std::fabs(g.centreY(cy)) >= 4.0) g.set(cx, cy, OccupancyGrid::kOccupied);
    }
  }
  for (int k = 0; k < 8; ++k) {
    Costmap costmap(g);
    const Pose2D start{8.86, 3.26, -M_PI + k * M_PI / 4};
    if (costmap.footprintInCollision(start)) continue;  // that heading does not fit there
    Navigator nav;
    const Outcome r = navigate(g, costmap, nav, start, {-4.0, 1.0, 0.0}, 200.0);
    EXPECT_EQ(r.state, Navigator::State::kSucceeded) << "heading " << start.theta << ": " << r.reason;
    EXPECT_EQ(r.collisions, 0) << "heading " << start.theta;
  }
}

TEST(Navigator, RejectsGoalsInWallsAndBehindAClosedWall) {
  const OccupancyGrid map = room(0.0);
  Costmap costmap(map);
  Navigator nav;
  std::string reason;
  EXPECT_FALSE(nav.setGoal({6.0, 4.0, 0.0}, {2.0, 2.0, 0.0}, 0.0, costmap, reason));
  EXPECT_NE(reason.find("obstacle"), std::string::npos) << reason;
  EXPECT_EQ(nav.state(), Navigator::State::kAborted);
  EXPECT_FALSE(nav.setGoal({10.0, 4.0, 0.0}, {2.0, 2.0, 0.0}, 0.0, costmap, reason));
  EXPECT_NE(reason.find("unreachable"), std::string::npos) << reason;
  EXPECT_FALSE(nav.setGoal({40.0, 4.0, 0.0}, {2.0, 2.0, 0.0}, 0.0, costmap, reason));
  EXPECT_NE(reason.find("outside the map"), std::string::npos) << reason;
}

TEST(Navigator, RecoversTwiceThenAbortsWhenTheDoorStaysBlocked) {
  const OccupancyGrid map = room(1.4);
  Costmap costmap(map);
  Navigator nav;
  // A person stands in the door from t = 1 s on.
  const Outcome r = navigate(map, costmap, nav, {2.0, 4.0, 0.0}, {10.0, 4.0, 0.0}, 300.0, [](double t, Costmap& c) {
    if (std::fabs(t - 1.0) < 1e-6) {
      std::vector<wheelchair_hw::Point2D> person;
      for (double y = 3.2; y <= 4.8; y += 0.05) person.push_back({6.0, y});
      c.markPoints(person);
    }
  });
  EXPECT_EQ(r.state, Navigator::State::kAborted);
  EXPECT_EQ(r.recoveries, 2);
  EXPECT_NE(r.reason.find("2 recoveries"), std::string::npos) << r.reason;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LT(r.time_s, 120.0);  // no endless spinning
}

// A person steps in front of the chair on its way to the door: the way round
// takes the lattice planner more states than its budget allows. By default
// that starts a recovery; without recover_when_out_of_time the goal is
// aborted at once as too hard (what an explorer wants: another frontier).
TEST(Navigator, AbortsAtOnceWhenTheReplanRunsOutOfBudgetIfAskedTo) {
  const OccupancyGrid map = room(1.4);
  const Pose2D start{2.0, 4.0, 0.0}, goal{10.0, 4.0, 0.0};
  auto person = [](double t, Costmap& c) {
    if (std::fabs(t - 2.0) < 1e-6) {
      std::vector<wheelchair_hw::Point2D> p;
      for (double y = 3.0; y <= 5.0; y += 0.05) p.push_back({4.2, y});
      c.markPoints(p);
    }
  };
  // The budget: enough for the way to the door (its first search has 0.4 of
  // it), not for the way round the person.
  const int straight = LatticePlanner().plan(Costmap(map), start, goal).expanded;
  Costmap blocked(map);
  person(2.0, blocked);
  const int round = LatticePlanner().plan(blocked, {2.8, 4.0, 0.0}, goal).expanded;
  ASSERT_GT(round, 4 * straight);
  Navigator::Options o;
  o.use_lattice_planner = true;
  o.lattice.max_expansions = 3 * straight;
  o.lattice.time_limit_s = 10.0;
  o.recover_when_out_of_time = false;
  Costmap costmap(map);
  Navigator nav(o);
  const Outcome r = navigate(map, costmap, nav, start, goal, 300.0, person);
  EXPECT_EQ(r.state, Navigator::State::kAborted);
  EXPECT_NE(r.reason.find("too hard to plan"), std::string::npos) << r.reason;
  EXPECT_EQ(r.recoveries, 0);
  EXPECT_EQ(r.collisions, 0);
  // The default: recoveries (backing off, a turn on the spot) before giving up, 20 s and more later.
  o.recover_when_out_of_time = true;
  Costmap costmap2(map);
  Navigator recovering(o);
  const Outcome q = navigate(map, costmap2, recovering, start, goal, 300.0, person);
  EXPECT_GE(q.recoveries, 1) << q.reason;
  EXPECT_GT(q.time_s, r.time_s + 20.0);
}

// A dead end 0.75 m wide, its only way out on the costmap a right-angle
// corner the chair (1.2 m long) cannot turn; the door at its other end, into
// the room with the goal, is still closed on the costmap (`door_open`: the
// world's). The lattice plan fails for where the chair stands, not for the goal.
OccupancyGrid deadEndWithADoor(bool door_open) {
  OccupancyGrid g(200, 160, 0.05, 0.0, 0.0, OccupancyGrid::kOccupied);
  auto fill = [&](double x0, double y0, double x1, double y1, int8_t v) {
    for (int y = 0; y < g.height(); ++y) {
      for (int x = 0; x < g.width(); ++x) {
        const double cx = (x + 0.5) * 0.05, cy = (y + 0.5) * 0.05;
        if (cx >= x0 && cx <= x1 && cy >= y0 && cy <= y1) g.set(x, y, v);
      }
    }
  };
  fill(0.1, 0.1, 1.9, 7.9, OccupancyGrid::kFree);   // the room with the goal
  fill(0.1, 5.0, 9.9, 7.9, OccupancyGrid::kFree);   // and the one the corner leads to
  fill(1.9, 1.0, 5.0, 1.75, OccupancyGrid::kFree);  // the dead end, along x
  fill(4.25, 1.0, 5.0, 5.05, OccupancyGrid::kFree);  // the corner and the passage up
  if (!door_open) fill(1.85, 0.9, 2.0, 1.85, OccupancyGrid::kOccupied);
  return g;
}

// Boxed in: the goal is not rejected, the chair recovers, and once the door
// shows open it drives through to the goal.
TEST(Navigator, ABoxedInChairRecoversInsteadOfRejectingTheGoal) {
  const OccupancyGrid world = deadEndWithADoor(true);
  Navigator::Options o;
  o.use_lattice_planner = true;
  Costmap costmap(deadEndWithADoor(false));
  Navigator nav(o);
  const Pose2D start{3.2, 1.375, M_PI}, goal{1.0, 3.0, M_PI / 2};
  std::string reason;
  ASSERT_TRUE(nav.setGoal(goal, start, 0.0, costmap, reason)) << reason;
  EXPECT_EQ(nav.state(), Navigator::State::kRecovering);
  EXPECT_NE(reason.find("boxed in"), std::string::npos) << reason;
  EXPECT_EQ(nav.recoveries(), 1);
  nav.cancel();
  Navigator fresh(o);
  const Outcome r = navigate(world, costmap, fresh, start, goal, 200.0, [&](double t, Costmap& c) {
    if (std::fabs(t - 1.0) < 1e-6) c.setMap(world);  // the door shows open
  });
  EXPECT_EQ(r.state, Navigator::State::kSucceeded) << r.reason;
  EXPECT_GE(r.recoveries, 1);
  EXPECT_EQ(r.collisions, 0);
  // The door stays closed: two recoveries, then the goal is aborted with the reason.
  Costmap closed(deadEndWithADoor(false));
  Navigator stuck(o);
  const Outcome q = navigate(world, closed, stuck, start, goal, 300.0);
  EXPECT_EQ(q.state, Navigator::State::kAborted);
  EXPECT_EQ(q.recoveries, 2);
  EXPECT_NE(q.reason.find("2 recoveries"), std::string::npos) << q.reason;
  EXPECT_NE(q.reason.find("boxed in"), std::string::npos) << q.reason;
  EXPECT_LT(q.time_s, 120.0);  // no endless spinning
}

// Odometry through ROS comes late and noisy; limiting the acceleration against
// it kept the chair at half its speed. 8 m at 0.4 m/s: 20 s.
TEST(Navigator, KeepsItsSpeedWhenTheMeasuredVelocityComesLate) {
  const OccupancyGrid map = room(8.0);
  Costmap costmap(map);
  Navigator nav;
  const Pose2D goal{10.5, 4.0, 0.0};
  const Outcome r = navigate(map, costmap, nav, {2.5, 4.0, 0.0}, goal, 120.0, {}, 4, 0.2);
  EXPECT_EQ(r.state, Navigator::State::kSucceeded) << r.reason;
  EXPECT_LT(r.time_s, 26.0);
  EXPECT_EQ(r.collisions, 0);
}

// A pose that swings to and fro on the spot (a chair held back, or a pose
// jumping about) is no progress: recoveries, then an abort with the reason,
// never an endless "following".
TEST(Navigator, SwingingOnTheSpotIsNoProgress) {
  const OccupancyGrid map = room(1.4);
  Costmap costmap(map);
  Navigator nav;
  std::string reason;
  ASSERT_TRUE(nav.setGoal({4.5, 2.0, 0.0}, {2.0, 2.0, 0.0}, 0.0, costmap, reason)) << reason;
  Navigator::Output out;
  double t = 0.0;
  for (; t < 300.0 && out.state != Navigator::State::kAborted; t += 0.1) {
    const int swing = static_cast<int>(t / 2.0) % 2;
    const Pose2D pose{2.0 + 0.1 * swing, 2.0, swing ? 0.6 : -0.6};
    out = nav.update(pose, t, {}, t, 0.1, costmap);
    ASSERT_NE(out.state, Navigator::State::kSucceeded);
  }
  EXPECT_EQ(out.state, Navigator::State::kAborted);
  EXPECT_NE(out.reason.find("no progress"), std::string::npos) << out.reason;
  EXPECT_EQ(nav.recoveries(), 2);
  EXPECT_LT(t, 150.0);
}

TEST(Navigator, AStalePoseStopsTheChair) {
  const OccupancyGrid map = room(1.4);
  Costmap costmap(map);
  Navigator nav;
  std::string reason;
  ASSERT_TRUE(nav.setGoal({4.0, 2.0, 0.0}, {2.0, 2.0, 0.0}, 0.0, costmap, reason)) << reason;
  const Navigator::Output out = nav.update({2.0, 2.0, 0.0}, 0.0, {0.3, 0.0}, 2.0, 0.05, costmap);
  EXPECT_EQ(out.command.linear, 0.0);
  EXPECT_EQ(out.command.angular, 0.0);
  EXPECT_NE(out.reason.find("stale"), std::string::npos);
}

}  // namespace
}  // namespace wheelchair_nav
