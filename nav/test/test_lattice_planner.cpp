// The lattice planner on hand-made maps: a path through a door the chair must
// turn into from a corridor, made only of moves a differential drive can make
// (straight along the heading, turns on the spot), clear of walls all along;
// backing out of a dead end; the same path every time; clear reasons for
// goals it cannot reach, and for a start the chair is boxed in at; no budget
// spent on a search that cannot end. And the controller driving the simulated chair along
// such paths.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_nav/costmap.h"
#include "wheelchair_nav/drivable_path.h"
#include "wheelchair_nav/lattice_planner.h"
#include "wheelchair_nav/pure_pursuit_controller.h"
#include "wheelchair_sim/grid_world.h"
#include "wheelchair_sim/odometry_noise.h"
#include "wheelchair_sim/simulation.h"

namespace wheelchair_nav {
namespace {

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;
using wheelchair_hw::VelocityCommand;

constexpr double kRes = 0.05;

void fill(OccupancyGrid& g, double x0, double y0, double x1, double y1, int8_t value) {
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const double cx = (x + 0.5) * kRes, cy = (y + 0.5) * kRes;
      if (cx >= x0 && cx <= x1 && cy >= y0 && cy <= y1) g.set(x, y, value);
    }
  }
}

// A corridor 1.8 m wide (y 0.1..1.9) along x 0.1..9.9, and above it a room
// (y 2.0..5.9) behind a wall with a door 0.85 m wide at x 5.0..5.85.
OccupancyGrid corridorAndRoom(bool door_open = true) {
  OccupancyGrid g(200, 120, kRes, 0.0, 0.0, OccupancyGrid::kOccupied);
  fill(g, 0.1, 0.1, 9.9, 1.9, OccupancyGrid::kFree);
  fill(g, 0.1, 2.0, 9.9, 5.9, OccupancyGrid::kFree);
  if (door_open) fill(g, 5.0, 1.85, 5.85, 2.05, OccupancyGrid::kFree);
  return g;
}

// Every pose fits, and every step is one a differential drive makes: a turn
// on the spot (free all through) or a straight move along the heading.
void expectDrivable(const Costmap& cm, const std::vector<Pose2D>& path) {
  ASSERT_GE(path.size(), 2u);
  for (std::size_t i = 0; i < path.size(); ++i) {
    ASSERT_FALSE(cm.footprintInCollision(path[i])) << "pose " << i << " at " << path[i].x << ", " << path[i].y;
    if (i == 0) continue;
    const Pose2D& a = path[i - 1];
    const Pose2D& b = path[i];
    const double step = std::hypot(b.x - a.x, b.y - a.y);
    if (step < 1e-9) {
      EXPECT_TRUE(DrivablePath::turnFree(cm, a.x, a.y, a.theta, b.theta)) << "turn at pose " << i;
    } else {
      EXPECT_LE(step, 0.05 + 1e-9) << "pose " << i;
      EXPECT_NEAR(wheelchair_hw::normalizeAngle(std::atan2(b.y - a.y, b.x - a.x) - a.theta), 0.0, 1e-9)
          << "pose " << i - 1 << " does not face its move";
    }
  }
}

// Drives the simulated chair (no odometry noise, ground truth as the pose)
// along `path` with the controller at 20 Hz for at most 120 s.
struct Drive {
  bool reached = false;
  std::string blocked;  // the controller's reason, when it was blocked
  bool turned_on_the_spot = false;
  double slowest = 0.0;  // lowest linear command (m/s): negative when it backed up
  Pose2D end;
  int collisions = 0;
};

Drive driveAlong(const OccupancyGrid& map, const Costmap& cm, const std::vector<Pose2D>& path, bool with_reverse) {
  auto world = std::make_shared<wheelchair_sim::GridWorld>("test", map);
  wheelchair_sim::Simulation::Options so;
  so.start = path.front();
  wheelchair_sim::Simulation sim(world, wheelchair_hw::WheelchairModel(), {},
                                 wheelchair_sim::OdometryNoise::create("none"), so);
  PurePursuitController controller(PurePursuitController::Options::fromModel(wheelchair_hw::WheelchairModel()));
  controller.setPath(path, with_reverse);
  Drive d;
  const double dt = 0.05;
  for (double t = 0.0; t < 120.0 && !d.reached; t += dt) {
    const PurePursuitController::Output out = controller.compute(sim.groundTruth(), sim.velocity(), dt, &cm);
    if (out.status == PurePursuitController::Status::kBlocked) {
      d.blocked = out.reason + " at t " + std::to_string(t);
      break;
    }
    d.turned_on_the_spot = d.turned_on_the_spot || controller.turningOnTheSpot();
    d.reached = out.status == PurePursuitController::Status::kGoalReached;
    d.slowest = std::min(d.slowest, out.command.linear);
    for (int i = 0; i < 5; ++i) sim.step(out.command);
  }
  d.end = sim.groundTruth();
  d.collisions = sim.collisions();
  return d;
}

TEST(LatticePlanner, TurnsFromTheCorridorIntoTheDoor) {
  const Costmap cm(corridorAndRoom());
  const Pose2D start{1.0, 1.0, 0.0}, goal{5.425, 4.0, M_PI / 2};
  const LatticePlanner::Result r = LatticePlanner().plan(cm, start, goal);
  ASSERT_TRUE(r.ok) << r.reason;
  expectDrivable(cm, r.path);
  EXPECT_DOUBLE_EQ(r.path.front().x, start.x);
  EXPECT_DOUBLE_EQ(r.path.front().y, start.y);
  EXPECT_DOUBLE_EQ(r.path.back().x, goal.x);
  EXPECT_DOUBLE_EQ(r.path.back().y, goal.y);
  EXPECT_DOUBLE_EQ(r.path.back().theta, goal.theta);
  // It passes the doorway (y 1.9..2.0) within its middle, and turns on the spot somewhere.
  bool through_door = false, turns = false;
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    const Pose2D& p = r.path[i];
    if (p.y > 1.9 && p.y < 2.0) {
      through_door = true;
      EXPECT_NEAR(p.x, 5.425, 0.06);
    }
    if (i > 0 && std::hypot(p.x - r.path[i - 1].x, p.y - r.path[i - 1].y) < 1e-9) turns = true;
  }
  EXPECT_TRUE(through_door);
  EXPECT_TRUE(turns);
  // Not far off the shortest way: 4.4 m along, 3 m up.
  EXPECT_LT(r.length_m, 4.425 + 3.0 + 1.0);
  EXPECT_GT(r.expanded, 0);
}

TEST(LatticePlanner, GivesTheSamePathEveryTime) {
  const Costmap cm(corridorAndRoom());
  const Pose2D start{8.7, 1.2, 2.5}, goal{3.0, 5.0, 0.0};
  const LatticePlanner::Result a = LatticePlanner().plan(cm, start, goal);
  const LatticePlanner::Result b = LatticePlanner().plan(cm, start, goal);
  ASSERT_TRUE(a.ok) << a.reason;
  expectDrivable(cm, a.path);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    EXPECT_EQ(a.path[i].x, b.path[i].x);
    EXPECT_EQ(a.path[i].y, b.path[i].y);
    EXPECT_EQ(a.path[i].theta, b.path[i].theta);
  }
}

TEST(LatticePlanner, AnExpansionBudgetEndsTheSearchTheSameWayOnAnyMachine) {
  const Costmap cm(corridorAndRoom());
  const Pose2D start{8.7, 1.2, 2.5}, goal{3.0, 5.0, 0.0};
  const LatticePlanner::Result free_run = LatticePlanner().plan(cm, start, goal);
  ASSERT_TRUE(free_run.ok) << free_run.reason;
  // A budget well above what it needs: the same path, within the budget.
  LatticePlanner::Options o;
  o.max_expansions = 4 * free_run.expanded;
  const LatticePlanner::Result budgeted = LatticePlanner(o).plan(cm, start, goal);
  ASSERT_TRUE(budgeted.ok) << budgeted.reason;
  ASSERT_EQ(budgeted.path.size(), free_run.path.size());
  for (std::size_t i = 0; i < budgeted.path.size(); ++i) EXPECT_EQ(budgeted.path[i].x, free_run.path[i].x);
  EXPECT_LE(budgeted.expanded, o.max_expansions + 3);
  // Too small a budget: it gives up, says so, and has expanded no more than the budget (+1 per pass).
  o.max_expansions = free_run.expanded / 4;
  const LatticePlanner::Result starved = LatticePlanner(o).plan(cm, start, goal);
  EXPECT_FALSE(starved.ok);
  EXPECT_TRUE(starved.timed_out);
  EXPECT_NE(starved.reason.find("expansions"), std::string::npos) << starved.reason;
  EXPECT_LE(starved.expanded, o.max_expansions + 3);
  // And the same every time.
  EXPECT_EQ(LatticePlanner(o).plan(cm, start, goal).expanded, starved.expanded);
  o.max_expansions = -1;
  EXPECT_THROW(LatticePlanner{o}, std::invalid_argument);
}

TEST(LatticePlanner, ADoorTooNarrowForTheChairHasNoPath) {
  OccupancyGrid g = corridorAndRoom(false);
  fill(g, 5.0, 1.85, 5.55, 2.05, OccupancyGrid::kFree);  // 0.55 m: narrower than the chair (0.65 m)
  const Costmap cm(g);
  const LatticePlanner::Result r = LatticePlanner().plan(cm, {1.0, 1.0, 0.0}, {5.3, 4.0, M_PI / 2});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("no path"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.path.empty());
}

// A room 9.8 x 5.8 m with a niche 0.75 m wide in its top wall: the chair (0.65 m)
// fits in the niche only without the 4 cm clearance. The search with the
// clearance cannot end there, so it is skipped instead of searching the whole
// room first: the plan costs about what one without any clearance costs.
TEST(LatticePlanner, AGoalReachableOnlyWithoutTheClearanceIsFoundWithoutSearchingEverywhereFirst) {
  OccupancyGrid g(200, 160, kRes, 0.0, 0.0, OccupancyGrid::kOccupied);
  fill(g, 0.1, 0.1, 9.9, 5.9, OccupancyGrid::kFree);
  fill(g, 4.655, 5.8, 5.395, 7.85, OccupancyGrid::kFree);  // 15 cells, centred on x = 5.025
  const Costmap cm(g);
  const Pose2D start{1.0, 1.0, 0.0}, goal{5.025, 6.925, M_PI / 2};
  LatticePlanner::Options o;
  o.max_expansions = 2000000;
  o.time_limit_s = 60.0;
  const LatticePlanner::Result r = LatticePlanner(o).plan(cm, start, goal);
  ASSERT_TRUE(r.ok) << r.reason;
  expectDrivable(cm, r.path);
  EXPECT_DOUBLE_EQ(r.path.back().x, goal.x);
  EXPECT_DOUBLE_EQ(r.path.back().y, goal.y);
  EXPECT_FALSE(DrivablePath::clear(cm, r.path.back(), o.clearance_m));  // the clearance was given up
  o.clearance_m = 0.0;
  const LatticePlanner::Result bare = LatticePlanner(o).plan(cm, start, goal);
  ASSERT_TRUE(bare.ok) << bare.reason;
  // Searching the room with the clearance first takes ~500 000 expansions.
  EXPECT_LT(r.expanded, 2 * bare.expanded + 1000) << "bare search: " << bare.expanded;
}

// A dead-end passage 0.75 m wide whose only way out is a right-angle corner
// into another such passage: the grid's disc (0.65 m) rounds it, the chair
// (1.2 m long) cannot turn there. Starting in the dead end, the plan fails
// because of where the chair stands, and says so; a goal that is itself cut
// off is not blamed on the start.
OccupancyGrid deadEndBehindACorner() {
  OccupancyGrid g(200, 160, kRes, 0.0, 0.0, OccupancyGrid::kOccupied);
  fill(g, 1.0, 1.0, 4.0, 1.75, OccupancyGrid::kFree);   // the dead end, along x
  fill(g, 3.25, 1.0, 4.0, 5.05, OccupancyGrid::kFree);  // the passage up
  fill(g, 1.0, 5.0, 9.0, 7.9, OccupancyGrid::kFree);    // a room
  return g;
}

TEST(LatticePlanner, SaysWhenTheChairIsBoxedInWhereItStands) {
  const Costmap cm(deadEndBehindACorner());
  const LatticePlanner::Result r = LatticePlanner().plan(cm, {2.0, 1.375, 0.0}, {6.0, 6.5, 0.0});
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.boxed_in);
  EXPECT_NE(r.reason.find("boxed in"), std::string::npos) << r.reason;
  // From the room, the dead end is the goal's trouble, not the start's (the
  // whole room is searched first: a budget instead of the time limit).
  LatticePlanner::Options o;
  o.max_expansions = 3000000;
  o.time_limit_s = 60.0;
  const LatticePlanner::Result back = LatticePlanner(o).plan(cm, {6.0, 6.5, 0.0}, {2.0, 1.375, 0.0});
  EXPECT_FALSE(back.ok);
  EXPECT_FALSE(back.boxed_in);
  EXPECT_NE(back.reason.find("no way for the footprint"), std::string::npos) << back.reason;
}

// A passage 0.72 m wide running at 0.88 rad (between the lattice headings
// 0.79 and 0.98) into a room: the chair in it, facing along it, cannot turn
// to any lattice heading, so the path first goes straight ahead into the room.
TEST(LatticePlanner, DrivesStraightOutOfAPassageWhereItCannotTurn) {
  const double along_passage = 0.88;
  OccupancyGrid g(200, 160, kRes, 0.0, 0.0, OccupancyGrid::kOccupied);
  fill(g, 0.1, 3.5, 9.9, 7.9, OccupancyGrid::kFree);
  const double ux = std::cos(along_passage), uy = std::sin(along_passage);
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const double px = (x + 0.5) * kRes - 2.0, py = (y + 0.5) * kRes - 0.5;
      const double along = px * ux + py * uy, across = -px * uy + py * ux;
      if (along >= 0.0 && along <= 4.2 && std::fabs(across) <= 0.36) g.set(x, y, OccupancyGrid::kFree);
    }
  }
  const Costmap cm(g);
  // The chair's back 0.5 m in the passage, its front 0.4 m short of the room (y = 3.5).
  const double t = (3.5 - 0.5) / uy - 0.7 - 0.4;
  const Pose2D start{2.0 + t * ux, 0.5 + t * uy, along_passage};
  ASSERT_FALSE(cm.footprintInCollision(start));
  const Pose2D goal{1.5, 5.5, M_PI};
  LatticePlanner::Options no_run_up;
  no_run_up.max_straight_start_m = 0.0;
  const LatticePlanner::Result stuck = LatticePlanner(no_run_up).plan(cm, start, goal);
  EXPECT_FALSE(stuck.ok);
  EXPECT_NE(stuck.reason.find("cannot turn where it stands"), std::string::npos) << stuck.reason;
  EXPECT_TRUE(stuck.boxed_in);
  const LatticePlanner::Result r = LatticePlanner().plan(cm, start, goal);
  ASSERT_TRUE(r.ok) << r.reason;
  for (const Pose2D& p : r.path) ASSERT_FALSE(cm.footprintInCollision(p)) << p.x << ", " << p.y << ", " << p.theta;
  // Straight ahead, still facing along the passage (a small turn it has room
  // for aside), until it is out in the room.
  double run_up = 0.0;
  for (std::size_t i = 1; i < r.path.size() && std::fabs(r.path[i].theta - along_passage) < 0.05; ++i) {
    run_up = std::hypot(r.path[i].x - start.x, r.path[i].y - start.y);
  }
  EXPECT_GT(run_up, 0.4);
  EXPECT_DOUBLE_EQ(r.path.back().x, goal.x);
}

// A room with a dead-end passage 0.8 m wide off it: the chair at the end of
// the passage, facing the end, cannot turn anywhere in it.
OccupancyGrid roomWithDeadEnd() {
  OccupancyGrid g(160, 90, kRes, 0.0, 0.0, OccupancyGrid::kOccupied);
  fill(g, 0.1, 0.1, 4.0, 4.4, OccupancyGrid::kFree);
  fill(g, 4.0, 1.6, 7.0, 2.4, OccupancyGrid::kFree);
  return g;
}

TEST(LatticePlanner, BacksOutOfADeadEnd) {
  const Costmap cm(roomWithDeadEnd());
  const Pose2D start{6.0, 2.0, 0.0}, goal{2.0, 3.2, M_PI / 2};
  LatticePlanner::Options forwards_only;
  forwards_only.allow_reverse = false;
  const LatticePlanner::Result stuck = LatticePlanner(forwards_only).plan(cm, start, goal);
  EXPECT_FALSE(stuck.ok);
  EXPECT_NE(stuck.reason.find("no path"), std::string::npos) << stuck.reason;
  const LatticePlanner::Result r = LatticePlanner().plan(cm, start, goal);
  ASSERT_TRUE(r.ok) << r.reason;
  // Every pose fits, and the chair backs (faces away from its move) until it is out in the room.
  double backed = 0.0;
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    ASSERT_FALSE(cm.footprintInCollision(r.path[i])) << "pose " << i;
    if (i == 0) continue;
    const Pose2D& a = r.path[i - 1];
    const Pose2D& b = r.path[i];
    const double along = (b.x - a.x) * std::cos(a.theta) + (b.y - a.y) * std::sin(a.theta);
    if (along < -1e-9) backed += -along;
  }
  EXPECT_GT(backed, 6.0 - 4.0);
}

TEST(LatticePlanner, TheControllerBacksOutAlongItsPath) {
  const OccupancyGrid map = roomWithDeadEnd();
  const Costmap cm(map);
  const Pose2D start{6.0, 2.0, 0.0}, goal{2.0, 3.2, M_PI / 2};
  const LatticePlanner::Result plan = LatticePlanner().plan(cm, start, goal);
  ASSERT_TRUE(plan.ok) << plan.reason;
  const Drive d = driveAlong(map, cm, plan.path, true);
  EXPECT_EQ(d.blocked, "");
  EXPECT_TRUE(d.reached) << "ended at " << d.end.x << ", " << d.end.y;
  EXPECT_LT(d.slowest, -0.1);  // it backed up
  EXPECT_GE(d.slowest, -0.4 - 1e-9);
  EXPECT_EQ(d.collisions, 0);
  EXPECT_LT(std::hypot(d.end.x - goal.x, d.end.y - goal.y), 0.2 + 0.02);
}

TEST(LatticePlanner, BadGoalsAndPosesGiveReasons) {
  const Costmap cm(corridorAndRoom());
  const LatticePlanner planner;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(planner.plan(cm, {nan, 1.0, 0.0}, {3.0, 1.0, 0.0}).reason.find("not finite"), std::string::npos);
  EXPECT_NE(planner.plan(cm, {1.0, 1.0, 0.0}, {3.0, 1.0, nan}).reason.find("not finite"), std::string::npos);
  EXPECT_NE(planner.plan(cm, {1.0, 1.0, 0.0}, {30.0, 1.0, 0.0}).reason.find("outside the map"), std::string::npos);
  // In the wall between corridor and room.
  EXPECT_NE(planner.plan(cm, {1.0, 1.0, 0.0}, {2.0, 1.95, 0.0}).reason.find("obstacle"), std::string::npos);
  // A closed room: unreachable.
  const Costmap closed(corridorAndRoom(false));
  const LatticePlanner::Result r = planner.plan(closed, {1.0, 1.0, 0.0}, {3.0, 4.0, 0.0});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("unreachable"), std::string::npos) << r.reason;
  LatticePlanner::Options bad;
  bad.time_limit_s = 0.0;
  EXPECT_THROW(LatticePlanner{bad}, std::invalid_argument);
  bad = {};
  bad.unknown_cost = 300;
  EXPECT_THROW(LatticePlanner{bad}, std::invalid_argument);
  bad = {};
  bad.reverse_cost_factor = 0.5;
  EXPECT_THROW(LatticePlanner{bad}, std::invalid_argument);
}

// The controller drives the simulated chair along the lattice path from the
// corridor into the room: it arrives without touching a wall.
TEST(LatticePlanner, TheControllerDrivesItsPathThroughTheDoor) {
  const OccupancyGrid map = corridorAndRoom();
  const Costmap cm(map);
  const Pose2D start{1.0, 1.0, 0.0}, goal{5.425, 4.0, M_PI / 2};
  const LatticePlanner::Result plan = LatticePlanner().plan(cm, start, goal);
  ASSERT_TRUE(plan.ok) << plan.reason;
  const Drive d = driveAlong(map, cm, plan.path, false);
  EXPECT_EQ(d.blocked, "");
  EXPECT_TRUE(d.reached) << "ended at " << d.end.x << ", " << d.end.y;
  EXPECT_TRUE(d.turned_on_the_spot);
  EXPECT_EQ(d.collisions, 0);
  EXPECT_LT(std::hypot(d.end.x - goal.x, d.end.y - goal.y), 0.2 + 0.02);
}

}  // namespace
}  // namespace wheelchair_nav
