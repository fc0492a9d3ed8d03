// The explorer's goal choice on a hand-made map: a 2 m wide corridor known from
// x = 0 to 6 m, unknown beyond both ends (two frontiers of the same size).
#include <gtest/gtest.h>

#include <cmath>

#include "wheelchair_nav/explorer.h"

namespace wheelchair_nav {
namespace {

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;

OccupancyGrid corridor() {
  OccupancyGrid map(160, 40, 0.05, -1.0, 0.0, OccupancyGrid::kUnknown);
  for (int x = 20; x < 140; ++x) {
    for (int y = 0; y < 40; ++y) {
      map.set(x, y, y == 0 || y == 39 ? OccupancyGrid::kOccupied : OccupancyGrid::kFree);
    }
  }
  return map;
}

// The corridor and its costmap, for each test.
class ExplorerInCorridor : public ::testing::Test {
 protected:
  const OccupancyGrid map = corridor();
  const Costmap costmap{map, Costmap::Options()};
};

TEST_F(ExplorerInCorridor, WithAMarginTheGoalIsKept) {
  Explorer::Options o;
  o.switch_margin = 1.0;
  Explorer explorer(o);
  Explorer::Decision d = explorer.update(map, costmap, {2.0, 1.0, 0.0}, 0.0, Navigator::State::kIdle);
  ASSERT_EQ(d.kind, Explorer::Decision::Kind::kNewGoal);
  EXPECT_LT(d.goal.x, 1.0);  // the west end
  EXPECT_EQ(d.frontiers, 2u);
  // Driving, the chair passes the middle: the east end is now nearer, but not by
  // enough to beat the goal's frontier by switch_margin, so the goal stays.
  d = explorer.update(map, costmap, {4.5, 1.0, 0.0}, 5.0, Navigator::State::kFollowing);
  EXPECT_EQ(d.kind, Explorer::Decision::Kind::kKeep);
}

TEST_F(ExplorerInCorridor, ByDefaultTheBestFrontierWins) {
  Explorer explorer;
  ASSERT_EQ(explorer.update(map, costmap, {2.0, 1.0, 0.0}, 0.0, Navigator::State::kIdle).kind,
            Explorer::Decision::Kind::kNewGoal);
  const Explorer::Decision d = explorer.update(map, costmap, {4.5, 1.0, 0.0}, 5.0, Navigator::State::kFollowing);
  ASSERT_EQ(d.kind, Explorer::Decision::Kind::kNewGoal);
  EXPECT_GT(d.goal.x, 5.0);  // the east end
}

TEST_F(ExplorerInCorridor, AnAbortedGoalIsBlacklistedAndTheOtherFrontierFollows) {
  Explorer::Options o;
  o.blacklist_retries = 1;
  Explorer explorer(o);
  ASSERT_EQ(explorer.update(map, costmap, {2.0, 1.0, 0.0}, 0.0, Navigator::State::kIdle).kind,
            Explorer::Decision::Kind::kNewGoal);
  Explorer::Decision d = explorer.update(map, costmap, {2.0, 1.0, 0.0}, 1.0, Navigator::State::kAborted);
  ASSERT_EQ(d.kind, Explorer::Decision::Kind::kNewGoal);
  EXPECT_GT(d.goal.x, 5.0);
  // Both blacklisted: the blacklist is cleared once, and the west end is tried again.
  d = explorer.update(map, costmap, {2.0, 1.0, 0.0}, 2.0, Navigator::State::kAborted);
  EXPECT_EQ(d.kind, Explorer::Decision::Kind::kKeep);
  EXPECT_NE(d.reason.find("cleared the blacklist (1 of 1)"), std::string::npos) << d.reason;
  d = explorer.update(map, costmap, {2.0, 1.0, 0.0}, 2.1, Navigator::State::kIdle);
  ASSERT_EQ(d.kind, Explorer::Decision::Kind::kNewGoal);
  EXPECT_LT(d.goal.x, 1.0);
  d = explorer.update(map, costmap, {2.0, 1.0, 0.0}, 3.0, Navigator::State::kAborted);
  ASSERT_EQ(d.kind, Explorer::Decision::Kind::kNewGoal);
  EXPECT_GT(d.goal.x, 5.0);
  d = explorer.update(map, costmap, {2.0, 1.0, 0.0}, 4.0, Navigator::State::kAborted);
  EXPECT_EQ(d.kind, Explorer::Decision::Kind::kDone);
  // The reason names the frontiers left: the corridor's two ends.
  EXPECT_EQ(d.reason, "no frontier with a reachable goal left (2: 1.90 m at (-0.02, 1.00), 1.90 m at (6.03, 1.00))");
}

TEST_F(ExplorerInCorridor, WithTheViewGainTheFrontierThatShowsMoreWinsAndIsKept) {
  // A wall 0.5 m beyond the west end: that frontier opens onto a pocket of
  // 0.9 m2, the east one onto the 2 m2 the map holds beyond it.
  OccupancyGrid walled = map;
  for (int y = 0; y < 40; ++y) walled.set(10, y, OccupancyGrid::kOccupied);
  const Costmap walled_costmap(walled, Costmap::Options());
  const Pose2D chair{2.0, 1.0, 0.0};
  // explore_lite's choice: the nearer of two frontiers of one size.
  Explorer nearest;
  Explorer::Decision d = nearest.update(walled, walled_costmap, chair, 0.0, Navigator::State::kIdle);
  ASSERT_EQ(d.kind, Explorer::Decision::Kind::kNewGoal);
  EXPECT_LT(d.goal.x, 2.0);
  Explorer::Options o;
  o.view_gain_scale = 0.4;
  Explorer explorer(o);
  d = explorer.update(walled, walled_costmap, chair, 0.0, Navigator::State::kIdle);
  ASSERT_EQ(d.kind, Explorer::Decision::Kind::kNewGoal);
  EXPECT_GT(d.goal.x, 4.0);
  EXPECT_NEAR(d.goal.theta, 0.0, 0.2);  // facing what it is to see
  // Back at the west end, where the west frontier would now cost less (the
  // distances differ by 4.4 m instead of 2 m), the goal stays.
  d = explorer.update(walled, walled_costmap, {0.8, 1.0, M_PI}, 5.0, Navigator::State::kFollowing);
  EXPECT_EQ(d.kind, Explorer::Decision::Kind::kKeep);
  d = nearest.update(walled, walled_costmap, {0.8, 1.0, M_PI}, 5.0, Navigator::State::kFollowing);
  EXPECT_EQ(d.kind, Explorer::Decision::Kind::kKeep);  // its goal is that end already
  o.view_gain_scale = -1.0;
  EXPECT_THROW(Explorer{o}, std::invalid_argument);
}

// The corridor with a room above it, 2 x 1 m, open to the unknown above, and
// joined to the corridor only by a 0.3 m gap in its wall: the room's frontier
// is the nearest, but the chair cannot get there.
OccupancyGrid corridorWithPocket() {
  OccupancyGrid map(160, 80, 0.05, -1.0, 0.0, OccupancyGrid::kUnknown);
  const OccupancyGrid c = corridor();
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 160; ++x) map.set(x, y, c.at(x, y));
  }
  for (int x = 78; x < 84; ++x) map.set(x, 39, OccupancyGrid::kFree);  // the gap
  for (int y = 40; y < 60; ++y) {
    for (int x = 58; x < 102; ++x) {
      map.set(x, y, x == 58 || x == 101 ? OccupancyGrid::kOccupied : OccupancyGrid::kFree);
    }
  }
  return map;
}

TEST(Explorer, AFrontierTheChairCannotReachIsPassedOver) {
  const OccupancyGrid map = corridorWithPocket();
  const Costmap costmap(map, Costmap::Options());
  const Pose2D chair{3.0, 1.0, M_PI / 2};
  // As explore_lite (the default): the room's frontier, nearest, is the goal;
  // its goal pose fits the footprint, but no way through the gap does.
  Explorer anywhere;
  Explorer::Decision d = anywhere.update(map, costmap, chair, 0.0, Navigator::State::kIdle);
  ASSERT_EQ(d.kind, Explorer::Decision::Kind::kNewGoal);
  EXPECT_EQ(d.frontiers, 3u);
  EXPECT_GT(d.goal.y, 2.0);
  EXPECT_FALSE(costmap.footprintInCollision(d.goal));
  int cx = 0, cy = 0;
  ASSERT_TRUE(costmap.worldToCell(d.goal.x, d.goal.y, cx, cy));
  EXPECT_TRUE(std::isinf(anywhere.reachFrom(costmap, chair)[costmap.index(cx, cy)]));
  // With reachable_goals the goal for that frontier is one the chair can get
  // to: in the corridor below the gap, facing it, from where the sensors look
  // through; with goal_path_distance it still costs the least.
  Explorer::Options o;
  o.reachable_goals = true;
  o.goal_path_distance = true;
  Explorer explorer(o);
  d = explorer.update(map, costmap, chair, 0.0, Navigator::State::kIdle);
  ASSERT_EQ(d.kind, Explorer::Decision::Kind::kNewGoal);
  EXPECT_LT(d.goal.y, 2.0);
  EXPECT_NEAR(d.goal.x, 3.05, 0.2);
  EXPECT_NEAR(d.goal.theta, M_PI / 2, 0.2);
  ASSERT_TRUE(costmap.worldToCell(d.goal.x, d.goal.y, cx, cy));
  EXPECT_TRUE(std::isfinite(explorer.reachFrom(costmap, chair)[costmap.index(cx, cy)]));
}

TEST(Explorer, BadOptionsAreNamed) {
  Explorer::Options o;
  o.switch_margin = -1.0;
  try {
    Explorer explorer(o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("switch_margin"), std::string::npos);
  }
}

}  // namespace
}  // namespace wheelchair_nav
