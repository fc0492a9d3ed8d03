// The explorer's goal choice on a hand-made map: a 2 m wide corridor known from
// x = 0 to 6 m, unknown beyond both ends (two frontiers of the same size).
#include <gtest/gtest.h>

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
  EXPECT_EQ(d.reason, "no frontier with a reachable goal left");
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
