#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "wheelchair_nav/frontier_blacklist.h"
#include "wheelchair_nav/frontier_search.h"

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;
using wheelchair_nav::FrontierBlacklist;
using wheelchair_nav::FrontierSearch;

namespace {

void fillRect(OccupancyGrid& g, int x0, int y0, int x1, int y1, int8_t value) {
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) g.set(x, y, value);
  }
}

// Unknown everywhere but a free room (cells 10..60) walled at 9 and 61, with
// openings to the unknown: right wall y 20..44 (25 cells), left wall y 30..41
// (12 cells), top wall x 30..35 (6 cells). A free pocket at 70..90 borders the
// unknown too but cannot be reached from the room.
OccupancyGrid roomWithOpenings(bool open = true) {
  OccupancyGrid g(100, 100, 0.05, 0.0, 0.0, OccupancyGrid::kUnknown);
  fillRect(g, 9, 9, 61, 61, OccupancyGrid::kOccupied);
  fillRect(g, 10, 10, 60, 60, OccupancyGrid::kFree);
  if (open) {
    fillRect(g, 61, 20, 61, 44, OccupancyGrid::kUnknown);
    fillRect(g, 9, 30, 9, 41, OccupancyGrid::kUnknown);
    fillRect(g, 30, 61, 35, 61, OccupancyGrid::kUnknown);
  }
  fillRect(g, 70, 70, 90, 90, OccupancyGrid::kFree);
  return g;
}

const Pose2D kRobot(0.775, 1.775, 0.0);  // cell (15, 35)

}  // namespace

TEST(FrontierSearch, FindsBothOpeningsWithSizesAndOrder) {
  FrontierSearch::Options o;
  o.potential_scale = 3.0;  // distance weighs most: the near opening first
  const auto frontiers = FrontierSearch(o).search(roomWithOpenings(), kRobot);
  ASSERT_EQ(frontiers.size(), 2u);  // the 0.3 m opening is below min_frontier_size
  const auto& left = frontiers[0];
  const auto& right = frontiers[1];
  EXPECT_EQ(left.size, 12);
  EXPECT_NEAR(left.size_m, 0.6, 1e-9);
  EXPECT_NEAR(left.min_distance, 0.3, 1e-9);
  EXPECT_NEAR(left.nearest.x, 0.475, 1e-9);
  EXPECT_NEAR(left.nearest.y, 1.775, 1e-9);
  EXPECT_NEAR(left.centroid.x, 0.475, 1e-9);
  EXPECT_NEAR(left.centroid.y, 36.0 * 0.05, 1e-9);
  EXPECT_NEAR(left.cost, 3.0 * 0.3 - 0.6, 1e-9);
  EXPECT_EQ(right.size, 25);
  EXPECT_EQ(right.points.size(), 25u);
  EXPECT_NEAR(right.centroid.x, 61.5 * 0.05, 1e-9);
  EXPECT_NEAR(right.centroid.y, 32.5 * 0.05, 1e-9);
  EXPECT_NEAR(right.min_distance, 2.3, 1e-9);
  EXPECT_NEAR(right.cost, 3.0 * 2.3 - 1.25, 1e-9);
  // The formula, as the explorer uses it for other distances.
  EXPECT_DOUBLE_EQ(FrontierSearch(o).cost(right.min_distance, right.size_m), right.cost);
  EXPECT_DOUBLE_EQ(FrontierSearch(o).cost(1.0, 0.5), 3.0 * 1.0 - 0.5);
}

TEST(FrontierSearch, ByDefaultSizeWeighsMoreThanDistance) {
  // explore_lite's defaults (potential 3, gain 1, both terms times the 0.05 m resolution):
  // the 1.25 m opening 2.3 m away beats the 0.6 m one 0.3 m away.
  const auto frontiers = FrontierSearch().search(roomWithOpenings(), kRobot);
  ASSERT_EQ(frontiers.size(), 2u);
  EXPECT_EQ(frontiers[0].size, 25);
  EXPECT_NEAR(frontiers[0].cost, 0.15 * 2.3 - 1.25, 1e-9);
}

TEST(FrontierSearch, PathDistanceGoesRoundAWall) {
  // A wall at x = 12 from y = 10 to 58 between the robot (15, 35) and the left
  // opening: 0.3 m away in a straight line, about 2.4 m round the wall's end.
  OccupancyGrid g = roomWithOpenings();
  fillRect(g, 12, 10, 12, 58, OccupancyGrid::kOccupied);
  FrontierSearch::Options o;
  o.potential_scale = 3.0;
  const auto straight = FrontierSearch(o).search(g, kRobot);
  ASSERT_EQ(straight.size(), 2u);
  EXPECT_EQ(straight[0].size, 12);  // the left opening first, as the crow flies
  o.path_distance = true;
  const auto path = FrontierSearch(o).search(g, kRobot);
  ASSERT_EQ(path.size(), 2u);
  EXPECT_EQ(path[0].size, 25);  // the right one, now the nearer way
  EXPECT_NEAR(path[0].path_distance, 46 * 0.05, 1e-9);  // 45 steps to x = 60, one more into the opening
  EXPECT_NEAR(path[0].cost, 3.0 * 46 * 0.05 - 1.25, 1e-9);
  EXPECT_NEAR(path[1].min_distance, 0.3, 1e-9);
  EXPECT_GT(path[1].path_distance, 2.2);
  EXPECT_LT(path[1].path_distance, 2.6);
}

TEST(FrontierSearch, MinSizeAndScalesChangeTheAnswer) {
  FrontierSearch::Options o;
  o.min_frontier_size = 0.2;
  const auto all = FrontierSearch(o).search(roomWithOpenings(), kRobot);
  ASSERT_EQ(all.size(), 3u);
  int small = 0;
  for (const auto& f : all) small += f.size == 6;
  EXPECT_EQ(small, 1);
  for (std::size_t k = 1; k < all.size(); ++k) EXPECT_LE(all[k - 1].cost, all[k].cost);

  // With the gain weighted up, the big opening wins despite its distance.
  o = FrontierSearch::Options();
  o.gain_scale = 10.0;
  const auto greedy = FrontierSearch(o).search(roomWithOpenings(), kRobot);
  ASSERT_EQ(greedy.size(), 2u);
  EXPECT_EQ(greedy[0].size, 25);
  EXPECT_EQ(greedy[1].size, 12);
}

TEST(FrontierSearch, BlacklistedFrontierIsSkipped) {
  const auto frontiers = FrontierSearch().search(roomWithOpenings(), kRobot);
  ASSERT_EQ(frontiers.size(), 2u);
  FrontierBlacklist blacklist;
  EXPECT_EQ(blacklist.filter(frontiers).size(), 2u);
  blacklist.add(frontiers[0].centroid);
  EXPECT_TRUE(blacklist.blocks(frontiers[0]));
  EXPECT_FALSE(blacklist.blocks(frontiers[1]));
  const auto left = blacklist.filter(frontiers);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0].size, frontiers[1].size);
  // Near is enough; far is not.
  EXPECT_TRUE(blacklist.contains({frontiers[0].centroid.x + 0.4, frontiers[0].centroid.y}));
  EXPECT_FALSE(blacklist.contains({frontiers[0].centroid.x + 0.6, frontiers[0].centroid.y}));
  blacklist.clear();
  EXPECT_TRUE(blacklist.empty());
  EXPECT_THROW(blacklist.add({std::nan(""), 0.0}), std::invalid_argument);
  FrontierBlacklist::Options bad;
  bad.radius = -1.0;
  EXPECT_THROW(FrontierBlacklist{bad}, std::invalid_argument);
}

TEST(FrontierSearch, ExploredClosedRoomHasNoFrontier) {
  EXPECT_TRUE(FrontierSearch().search(roomWithOpenings(false), kRobot).empty());
}

TEST(FrontierSearch, RobotOffFreeSpaceStartsFromTheNearestFreeCell) {
  // In the left wall, and in the unknown just outside it.
  EXPECT_EQ(FrontierSearch().search(roomWithOpenings(), Pose2D(0.475, 1.025, 0.0)).size(), 2u);
  EXPECT_EQ(FrontierSearch().search(roomWithOpenings(), Pose2D(0.425, 1.025, 0.0)).size(), 2u);
  // A map without any free cell has no frontier.
  const OccupancyGrid unknown(20, 20, 0.05, 0.0, 0.0, OccupancyGrid::kUnknown);
  EXPECT_TRUE(FrontierSearch().search(unknown, Pose2D(0.5, 0.5, 0.0)).empty());
}

TEST(FrontierSearch, BadInputThrows) {
  const FrontierSearch search;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(search.search(OccupancyGrid(), kRobot), std::invalid_argument);
  EXPECT_THROW(search.search(roomWithOpenings(), Pose2D(nan, 1.0, 0.0)), std::invalid_argument);
  try {
    search.search(roomWithOpenings(), Pose2D(7.0, 1.0, 0.0));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("outside the map"), std::string::npos);
  }
  FrontierSearch::Options o;
  o.min_frontier_size = -0.1;
  try {
    FrontierSearch s(o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_frontier_size"), std::string::npos);
  }
}
