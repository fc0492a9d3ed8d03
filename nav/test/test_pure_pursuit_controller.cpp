// The regulated pure pursuit controller driving the simulated chair (the
// lockstep wheelchair_sim::Simulation, ground truth as the pose) along planned
// paths: it reaches the goal within the tolerances without touching a wall,
// keeps the chair's limits, turns on the spot for a path behind it, and stops
// in front of an obstacle that appears on its path.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_nav/grid_planner.h"
#include "wheelchair_nav/pure_pursuit_controller.h"
#include "wheelchair_sim/grid_world.h"
#include "wheelchair_sim/odometry_noise.h"
#include "wheelchair_sim/simulation.h"

namespace wheelchair_nav {
namespace {

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;
using wheelchair_hw::VelocityCommand;

// 12 x 8 m with a wall at x = 6 and a 1.4 m door at y = 4.
OccupancyGrid roomWithDoor() {
  OccupancyGrid g(240, 160, 0.05, 0.0, 0.0, OccupancyGrid::kFree);
  for (int x = 0; x < 240; ++x) {
    for (int y = 0; y < 160; ++y) {
      const bool border = x < 2 || y < 2 || x >= 238 || y >= 158;
      const bool wall = x >= 119 && x <= 121 && std::fabs((y + 0.5) * 0.05 - 4.0) >= 0.7;
      if (border || wall) g.set(x, y, OccupancyGrid::kOccupied);
    }
  }
  return g;
}

struct DriveResult {
  bool reached = false;
  bool blocked = false;
  double time_s = 0.0;
  Pose2D end;
  int collisions = 0;
  double max_linear = 0.0, max_angular = 0.0, max_linear_accel = 0.0;
};

// Drives from start along `path` at 20 Hz, for at most limit_s.
DriveResult driveAlong(const OccupancyGrid& map, Costmap& costmap, const Pose2D& start,
                       const std::vector<Pose2D>& path, const PurePursuitController::Options& options, double limit_s,
                       const std::function<void(double, Costmap&)>& during = {}) {
  auto world = std::make_shared<wheelchair_sim::GridWorld>("room", map);
  wheelchair_sim::Simulation::Options so;
  so.start = start;
  wheelchair_sim::Simulation sim(world, wheelchair_hw::WheelchairModel(), {}, wheelchair_sim::OdometryNoise::create("none"), so);
  PurePursuitController controller(options);
  controller.setPath(path);
  DriveResult r;
  VelocityCommand command, last_velocity;
  const double dt = 0.05;
  for (double t = 0.0; t < limit_s; t += dt) {
    if (during) during(t, costmap);
    const PurePursuitController::Output out = controller.compute(sim.groundTruth(), sim.velocity(), dt, &costmap);
    command = out.command;
    if (out.status == PurePursuitController::Status::kGoalReached) {
      r.reached = true;
      r.time_s = t;
      break;
    }
    r.blocked = r.blocked || out.status == PurePursuitController::Status::kBlocked;
    r.max_linear = std::max(r.max_linear, std::fabs(command.linear));
    r.max_angular = std::max(r.max_angular, std::fabs(command.angular));
    for (int i = 0; i < 5; ++i) sim.step(command);
    r.max_linear_accel = std::max(r.max_linear_accel, std::fabs(sim.velocity().linear - last_velocity.linear) / dt);
    last_velocity = sim.velocity();
  }
  r.end = sim.groundTruth();
  r.collisions = sim.collisions();
  return r;
}

// Drives from start along the grid planner's path to goal.
DriveResult drive(const OccupancyGrid& map, Costmap& costmap, const Pose2D& start, const Pose2D& goal, double limit_s,
                  const std::function<void(double, Costmap&)>& during = {}) {
  const GridPlanner::Result plan = GridPlanner().plan(costmap, start, goal);
  EXPECT_TRUE(plan.ok) << plan.reason;
  return driveAlong(map, costmap, start, plan.path,
                    PurePursuitController::Options::fromModel(wheelchair_hw::WheelchairModel()), limit_s, during);
}

TEST(PurePursuitController, DrivesThroughTheDoorToTheGoal) {
  const OccupancyGrid map = roomWithDoor();
  Costmap costmap(map);
  const Pose2D start{2.0, 2.0, 0.0}, goal{10.0, 6.0, M_PI / 2};
  const DriveResult r = drive(map, costmap, start, goal, 120.0);
  ASSERT_TRUE(r.reached) << "ended at " << r.end.x << ", " << r.end.y;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LT(std::hypot(r.end.x - goal.x, r.end.y - goal.y), 0.2 + 0.02);
  EXPECT_LT(std::fabs(wheelchair_hw::normalizeAngle(r.end.theta - goal.theta)), 0.25 + 0.02);
  EXPECT_LE(r.max_linear, 0.4 + 1e-9);
  EXPECT_LE(r.max_angular, 0.3 + 1e-9);
  EXPECT_LE(r.max_linear_accel, 0.5 + 0.05);
  // About 10 m of path at up to 0.4 m/s, with turns: well under a minute.
  EXPECT_LT(r.time_s, 60.0);
}

TEST(PurePursuitController, TurnsOnTheSpotForAPathBehindIt) {
  const OccupancyGrid map = roomWithDoor();
  Costmap costmap(map);
  const Pose2D start{3.0, 4.0, 0.0}, goal{1.5, 4.0, M_PI};
  const DriveResult r = drive(map, costmap, start, goal, 60.0);
  ASSERT_TRUE(r.reached);
  EXPECT_EQ(r.collisions, 0);
}

// Beside the wall (its cells end at y = 0.1), too near to turn on the spot (the
// rear corner would sweep to y = 0.05), with the goal to the left: the chair
// turns on a forward arc instead, away from the wall.
TEST(PurePursuitController, TurnsOnAnArcWhereItCannotTurnOnTheSpot) {
  const OccupancyGrid map = roomWithDoor();
  Costmap costmap(map);
  const Pose2D start{3.0, 0.65, 0.0}, goal{3.0, 3.0, M_PI / 2};
  ASSERT_FALSE(costmap.footprintInCollision(start));
  ASSERT_TRUE(costmap.footprintInCollision({3.0, 0.65, 1.0}));  // half way round on the spot
  const DriveResult r = drive(map, costmap, start, goal, 60.0);
  ASSERT_TRUE(r.reached) << "ended at " << r.end.x << ", " << r.end.y;
  EXPECT_EQ(r.collisions, 0);
}

TEST(PurePursuitController, StopsInFrontOfAnObstacleOnThePath) {
  const OccupancyGrid map = roomWithDoor();
  Costmap costmap(map);
  const Pose2D start{1.5, 2.0, 0.0}, goal{5.0, 2.0, 0.0};
  // After 2 s a person steps in 1.5 m ahead of where the chair then is.
  const DriveResult r = drive(map, costmap, start, goal, 20.0, [](double t, Costmap& c) {
    if (std::fabs(t - 2.0) < 1e-6) {
      std::vector<wheelchair_hw::Point2D> person;
      for (double y = 1.6; y <= 2.4; y += 0.05) person.push_back({3.3, y});
      c.markPoints(person);
    }
  });
  EXPECT_FALSE(r.reached);
  EXPECT_TRUE(r.blocked);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LT(r.end.x + 0.7, 3.3);  // the front of the chair short of the person
}

TEST(PurePursuitController, WithNoRoomToTurnToTheGoalsHeadingItStopsThere) {
  // A passage 0.8 m wide along x: the chair at the goal's position cannot turn across it.
  OccupancyGrid g(120, 60, 0.05, 0.0, 0.0, OccupancyGrid::kOccupied);
  for (int y = 22; y < 38; ++y) {
    for (int x = 2; x < 118; ++x) g.set(x, y, OccupancyGrid::kFree);
  }
  const Costmap costmap(g);
  PurePursuitController controller;
  const Pose2D goal{3.0, 1.5, M_PI / 2};
  controller.setPath({{2.9, 1.5, 0.0}, {3.0, 1.5, 0.0}, goal});
  const PurePursuitController::Output out = controller.compute({3.0, 1.5, 0.0}, {}, 0.05, &costmap);
  EXPECT_EQ(out.status, PurePursuitController::Status::kGoalReached);
  EXPECT_NE(out.reason.find("no room to turn"), std::string::npos) << out.reason;
  EXPECT_EQ(out.command.angular, 0.0);
  // With room it turns.
  const Costmap open_floor(OccupancyGrid(120, 120, 0.05, 0.0, 0.0, OccupancyGrid::kFree));
  controller.setPath({{2.9, 3.0, 0.0}, {3.0, 3.0, 0.0}, {3.0, 3.0, M_PI / 2}});
  const PurePursuitController::Output turning = controller.compute({3.0, 3.0, 0.0}, {}, 0.05, &open_floor);
  EXPECT_EQ(turning.status, PurePursuitController::Status::kRotatingToGoal);
  EXPECT_GT(turning.command.angular, 0.0);
}

// A wall at x = 6 with a door the 0.65 m wide chair just fits through: the
// free cells span 0.7 m (y = 3.65..4.35), and the footprint counts the cells
// within half a cell of its edge.
OccupancyGrid wallWithNarrowDoor() {
  OccupancyGrid g(240, 160, 0.05, 0.0, 0.0, OccupancyGrid::kFree);
  for (int x = 0; x < 240; ++x) {
    for (int y = 0; y < 160; ++y) {
      const double cy = (y + 0.5) * 0.05;
      const bool border = x < 2 || y < 2 || x >= 238 || y >= 158;
      const bool wall = x >= 119 && x <= 121 && std::fabs(cy - 4.0) >= 0.375;
      if (border || wall) g.set(x, y, OccupancyGrid::kOccupied);
    }
  }
  return g;
}

std::vector<Pose2D> straightPath(const Pose2D& from, double to_x) {
  std::vector<Pose2D> path;
  for (double x = from.x; x <= to_x + 1e-9; x += 0.05) path.emplace_back(x, from.y, from.theta);
  return path;
}

// A straight path through the door's middle, as the lattice planner gives it,
// from a chair in front of the door a centimetre off the path and turned off
// it by two degrees.
TEST(PurePursuitController, KeepsToAPathThroughADoorItJustFits) {
  const OccupancyGrid map = wallWithNarrowDoor();
  const std::vector<Pose2D> path = straightPath({5.25, 4.0, 0.0}, 8.5);
  const Pose2D start{5.25, 4.01, 2.0 * M_PI / 180.0};
  const auto defaults = PurePursuitController::Options::fromModel(wheelchair_hw::WheelchairModel());
  Costmap costmap(map);
  for (const Pose2D& p : path) ASSERT_FALSE(costmap.footprintInCollision(p)) << p.x;
  ASSERT_FALSE(costmap.footprintInCollision(start));
  const DriveResult r = driveAlong(map, costmap, start, path, defaults, 60.0);
  ASSERT_TRUE(r.reached) << "ended at " << r.end.x << ", " << r.end.y;
  EXPECT_EQ(r.collisions, 0);
  // Without aiming nearer, aligning and creeping, the arc to the lookahead
  // point clips the door frame: the chair stays in front of the door.
  auto stopping = defaults;
  stopping.shorter_lookahead = false;
  stopping.align_when_blocked = false;
  stopping.creep_speed = 0.0;
  const DriveResult stopped = driveAlong(map, costmap, start, path, stopping, 60.0);
  EXPECT_FALSE(stopped.reached);
  EXPECT_TRUE(stopped.blocked);
  EXPECT_LT(stopped.end.x, 5.3);
}

TEST(PurePursuitController, NoPathAndBadInput) {
  PurePursuitController c;
  EXPECT_EQ(c.compute({0, 0, 0}, {}, 0.05, nullptr).status, PurePursuitController::Status::kNoPath);
  c.setPath({{0, 0, 0}, {1, 0, 0}});
  const auto out = c.compute({NAN, 0, 0}, {}, 0.05, nullptr);
  EXPECT_EQ(out.status, PurePursuitController::Status::kBlocked);
  EXPECT_EQ(out.command.linear, 0.0);
  PurePursuitController::Options o;
  o.max_lookahead_m = 0.1;
  EXPECT_THROW(PurePursuitController{o}, std::invalid_argument);
}

}  // namespace
}  // namespace wheelchair_nav
