// padToInclude: the map grown with unknown cells on the same grid, the old
// cells where they were; unchanged when the point already has its margin.
#include <gtest/gtest.h>

#include "wheelchair_nav/map_padding.h"

namespace wheelchair_nav {
namespace {

using wheelchair_hw::OccupancyGrid;

TEST(MapPadding, GrowsToHoldThePointWithItsMargin) {
  OccupancyGrid map(10, 10, 0.1, 1.0, 2.0, OccupancyGrid::kFree);
  map.set(3, 4, OccupancyGrid::kOccupied);
  EXPECT_FALSE(holdsWithMargin(map, 0.0, 2.5, 0.5));  // 1 m left of the map
  const OccupancyGrid out = padToInclude(map, 0.0, 2.5, 0.5);
  EXPECT_TRUE(holdsWithMargin(out, 0.0, 2.5, 0.5));
  EXPECT_NEAR(out.originX(), -0.5, 1e-9);
  EXPECT_NEAR(out.originY(), 2.0, 1e-9);
  EXPECT_EQ(out.width(), 25);
  EXPECT_EQ(out.height(), 10);
  int cx = 0, cy = 0;
  ASSERT_TRUE(out.cellOf(0.0, 2.5, cx, cy));
  EXPECT_EQ(out.at(cx, cy), OccupancyGrid::kUnknown);
  ASSERT_TRUE(out.cellOf(1.35, 2.45, cx, cy));  // the old cell (3, 4)
  EXPECT_EQ(out.at(cx, cy), OccupancyGrid::kOccupied);
  EXPECT_EQ(out.at(15, 0), OccupancyGrid::kFree);
}

TEST(MapPadding, LeavesAMapThatAlreadyHoldsThePoint) {
  OccupancyGrid map(40, 40, 0.05, 0.0, 0.0, OccupancyGrid::kFree);
  EXPECT_TRUE(holdsWithMargin(map, 1.0, 1.0, 0.5));
  EXPECT_FALSE(holdsWithMargin(map, 1.0, 1.0, 1.1));  // the margin reaches past the edge
  const OccupancyGrid out = padToInclude(map, 1.0, 1.0, 0.5);
  EXPECT_EQ(out.width(), 40);
  EXPECT_EQ(out.height(), 40);
  EXPECT_EQ(out.originX(), 0.0);
}

}  // namespace
}  // namespace wheelchair_nav
