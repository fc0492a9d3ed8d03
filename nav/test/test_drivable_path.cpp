// Drivable paths: straight runs facing along and turns on the spot, built
// through vertices only where the footprint stays clear.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_nav/costmap.h"
#include "wheelchair_nav/drivable_path.h"

namespace wheelchair_nav {
namespace {

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;

// 10 x 6 m, walls all round and a wall at y = 3 with a 0.85 m door at x 5.0..5.85.
OccupancyGrid roomWithDoor() {
  OccupancyGrid g(200, 120, 0.05, 0.0, 0.0, OccupancyGrid::kFree);
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 200; ++x) {
      const double cx = (x + 0.5) * 0.05;
      const bool border = x < 2 || y < 2 || x >= 198 || y >= 118;
      const bool wall = (y == 59 || y == 60) && !(cx > 5.0 && cx < 5.85);
      if (border || wall) g.set(x, y, OccupancyGrid::kOccupied);
    }
  }
  return g;
}

int spotTurns(const std::vector<Pose2D>& path) {
  int n = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y) < 1e-9) ++n;
  }
  return n;
}

TEST(DrivablePath, ThroughTheDoorSquareOn) {
  const Costmap cm(roomWithDoor());
  const Pose2D start{1.0, 1.0, 0.0}, goal{5.425, 5.0, M_PI / 2};
  std::vector<Pose2D> path;
  ASSERT_TRUE(DrivablePath::throughVertices(cm, start, {{5.425, 1.5}}, goal, 0.05, 0.2, path));
  EXPECT_DOUBLE_EQ(path.front().x, start.x);
  EXPECT_DOUBLE_EQ(path.back().x, goal.x);
  EXPECT_DOUBLE_EQ(path.back().y, goal.y);
  EXPECT_DOUBLE_EQ(path.back().theta, goal.theta);
  for (std::size_t i = 0; i < path.size(); ++i) {
    ASSERT_FALSE(cm.footprintInCollision(path[i])) << "pose " << i;
    if (i == 0) continue;
    const Pose2D& a = path[i - 1];
    const Pose2D& b = path[i];
    const double step = std::hypot(b.x - a.x, b.y - a.y);
    EXPECT_LE(step, 0.05 + 1e-9);
    if (step > 1e-9) {
      EXPECT_NEAR(wheelchair_hw::normalizeAngle(std::atan2(b.y - a.y, b.x - a.x) - a.theta), 0.0, 1e-9);
    }
  }
  // The turn onto the first run is small (0.11 rad), left to the controller;
  // at the vertex it turns on the spot, up through the door.
  EXPECT_EQ(spotTurns(path), 1);
}

TEST(DrivablePath, NotThroughTheWallNorIntoTheDoorAtAnAngle) {
  const Costmap cm(roomWithDoor());
  const Pose2D goal{5.425, 5.0, M_PI / 2};
  std::vector<Pose2D> path;
  // Straight up from x = 2: through the wall.
  EXPECT_FALSE(DrivablePath::throughVertices(cm, {2.0, 1.0, M_PI / 2}, {}, {2.0, 5.0, M_PI / 2}, 0.05, 0.2, path));
  // Diagonally from the far corner into the door: the chair's side hits the frame.
  EXPECT_FALSE(DrivablePath::throughVertices(cm, {1.0, 1.0, 0.0}, {}, goal, 0.05, 0.2, path));
  EXPECT_TRUE(path.empty());
}

TEST(DrivablePath, TurnsOnTheSpotWhereThereIsRoom) {
  const Costmap cm(roomWithDoor());
  EXPECT_TRUE(DrivablePath::turnFree(cm, 2.0, 1.5, 0.0, M_PI));
  EXPECT_TRUE(DrivablePath::turnFree(cm, 5.425, 3.0, M_PI / 2, M_PI / 2 + 0.05));
  // In the doorway it cannot turn across.
  EXPECT_FALSE(DrivablePath::turnFree(cm, 5.425, 3.0, M_PI / 2, 0.0));
  EXPECT_TRUE(DrivablePath::straightFree(cm, 5.425, 1.5, 5.425, 4.5));
  EXPECT_FALSE(DrivablePath::straightFree(cm, 5.2, 1.5, 5.2, 4.5));
}

TEST(DrivablePath, SmallTurnsAreLeftToTheController) {
  DrivablePath b(0.05, 0.2);
  b.start({0.0, 0.0, 0.0});
  b.turnTo(0.1, false);  // small: no pose of its own
  b.driveTo(1.0, 0.1);
  EXPECT_EQ(spotTurns(b.poses()), 0);
  b.turnTo(1.0, false);  // large: a turn on the spot
  EXPECT_EQ(spotTurns(b.poses()), 1);
  b.turnTo(1.1, true);   // small, but asked for
  EXPECT_EQ(spotTurns(b.poses()), 2);
  EXPECT_NEAR(b.length(), std::hypot(1.0, 0.1), 1e-12);
  EXPECT_THROW(DrivablePath(0.0, 0.2), std::invalid_argument);
}

// A passage 0.72 m wide at 0.88 rad, between two of 32 evenly spaced headings:
// the chair fits in it facing along, but in neither neighbouring heading, so
// it cannot turn into that pose there; in the open it can.
TEST(DrivablePath, TurnsIntoAPoseOnlyFromAHeadingItFitsIn) {
  const double along_passage = 0.88;
  OccupancyGrid g(200, 160, 0.05, 0.0, 0.0, OccupancyGrid::kOccupied);
  const double ux = std::cos(along_passage), uy = std::sin(along_passage);
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const double px = (x + 0.5) * 0.05, py = (y + 0.5) * 0.05;
      const double along = (px - 2.0) * ux + (py - 0.5) * uy, across = -(px - 2.0) * uy + (py - 0.5) * ux;
      const bool passage = along >= 0.0 && along <= 3.0 && std::fabs(across) <= 0.36;
      const bool room = px > 0.1 && px < 9.9 && py > 5.0 && py < 7.9;
      if (passage || room) g.set(x, y, OccupancyGrid::kFree);
    }
  }
  const Costmap cm(g);
  const Pose2D in_passage{2.0 + 1.5 * ux, 0.5 + 1.5 * uy, along_passage};
  ASSERT_FALSE(cm.footprintInCollision(in_passage));
  EXPECT_FALSE(DrivablePath::turnsInto(cm, in_passage));
  EXPECT_TRUE(DrivablePath::turnsInto(cm, {5.0, 6.4, along_passage}));
}

TEST(DrivablePath, DriveTimeCountsTheWayAndEveryTurn) {
  DrivablePath b(0.05, 0.2);
  b.start({0.0, 0.0, 0.0});
  b.driveTo(2.0, 0.0);
  b.turnTo(M_PI / 2, false);
  b.driveTo(2.0, 1.0);
  const std::vector<Pose2D>& path = b.poses();
  // 3 m at 0.5 m/s and a quarter turn at 0.25 rad/s, from the path's own start.
  EXPECT_NEAR(DrivablePath::driveTime(path, 0, path.front(), 0.5, 0.25), 6.0 + M_PI / 2 / 0.25, 1e-9);
  // A chair facing the other way first turns half round to the first pose's heading.
  EXPECT_NEAR(DrivablePath::driveTime(path, 0, {0.0, 0.0, M_PI}, 0.5, 0.25), 6.0 + 1.5 * M_PI / 0.25, 1e-9);
  // From the middle of the first run: the rest only, plus the way to that pose.
  std::size_t mid = 0;
  while (path[mid].x < 1.0 - 1e-9) ++mid;
  EXPECT_NEAR(DrivablePath::driveTime(path, mid, {0.9, 0.0, 0.0}, 0.5, 0.25), (0.1 + 2.0) / 0.5 + M_PI / 2 / 0.25, 1e-9);
  EXPECT_EQ(DrivablePath::driveTime(path, path.size(), path.front(), 0.5, 0.25), 0.0);
}

// A door the SLAM map shows 0.70 m wide (x 5.0..5.7) for the 0.65 m chair.
TEST(DrivablePath, SideSlackTakesTheChairThroughANarrowDoorButNotRoundInIt) {
  OccupancyGrid g = roomWithDoor();
  for (int x = 114; x < 117; ++x) {
    g.set(x, 59, OccupancyGrid::kOccupied);
    g.set(x, 60, OccupancyGrid::kOccupied);
  }
  Costmap::Options slack;
  slack.side_slack_m = 0.025;
  const Costmap whole(g), narrowed(g, slack);
  // 3 cm off the door's middle: the whole footprint touches the jamb's cells.
  EXPECT_FALSE(DrivablePath::straightFree(whole, 5.38, 2.0, 5.38, 4.0));
  EXPECT_TRUE(DrivablePath::straightFree(narrowed, 5.38, 2.0, 5.38, 4.0));
  EXPECT_TRUE(DrivablePath::straightFree(whole, 5.35, 2.0, 5.35, 4.0));
  // Turning with the door at its front sweeps the corners into the jambs: refused in both.
  EXPECT_FALSE(DrivablePath::turnFree(narrowed, 5.35, 2.5, M_PI / 2, M_PI / 2 + 0.2));
  EXPECT_FALSE(DrivablePath::turnFree(whole, 5.35, 2.5, M_PI / 2, M_PI / 2 + 0.2));
  // Beside the wall, turning 0.2 rad takes the whole footprint's front corner
  // into it and the narrowed one's not: the turn counts the whole one.
  EXPECT_TRUE(DrivablePath::clear(narrowed, {2.0, 2.505, 0.2}));
  EXPECT_FALSE(DrivablePath::clear(whole, {2.0, 2.505, 0.2}));
  EXPECT_FALSE(DrivablePath::turnFree(narrowed, 2.0, 2.505, 0.0, 0.2));
  // In the room the narrowed footprint turns as the whole one does.
  EXPECT_TRUE(DrivablePath::turnFree(narrowed, 3.0, 1.5, 0.0, M_PI));
  // The checked footprint is 5 cm narrower, no shorter.
  EXPECT_NEAR(narrowed.inscribedRadius(), 0.3, 1e-9);
  EXPECT_NEAR(narrowed.footprint().vertices()[0].x, whole.footprint().vertices()[0].x, 1e-12);
  Costmap::Options bad;
  bad.side_slack_m = 0.4;  // wider than half the chair
  EXPECT_THROW(Costmap(g, bad), std::invalid_argument);
  bad.side_slack_m = -0.01;
  EXPECT_THROW(Costmap(g, bad), std::invalid_argument);
}

}  // namespace
}  // namespace wheelchair_nav
