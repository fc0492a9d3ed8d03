// padToInclude: the map grown with unknown cells on the same grid, the old
// cells where they were; unchanged when the point already has its margin.
#include <gtest/gtest.h>

#include <cmath>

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

TEST(MapPadding, UnknownUnderTheFootprintBecomesFree) {
  OccupancyGrid map(60, 60, 0.05, 0.0, 0.0, OccupancyGrid::kUnknown);
  map.set(30, 30, OccupancyGrid::kOccupied);  // known cells stay as they are
  // A 1.0 x 0.4 m box round base_link, turned 90 degrees at (1.5, 1.5).
  const wheelchair_hw::Polygon box({{-0.5, -0.2}, {0.5, -0.2}, {0.5, 0.2}, {-0.5, 0.2}});
  EXPECT_TRUE(clearUnknownUnderFootprint(map, box, {1.5, 1.5, M_PI / 2}));
  int free_cells = 0;
  for (int cy = 0; cy < 60; ++cy) {
    for (int cx = 0; cx < 60; ++cx) {
      const double x = (cx + 0.5) * 0.05 - 1.5, y = (cy + 0.5) * 0.05 - 1.5;
      const bool inside = std::abs(x) < 0.2 && std::abs(y) < 0.5;  // turned: long along y
      if (cx == 30 && cy == 30) {
        EXPECT_EQ(map.at(cx, cy), OccupancyGrid::kOccupied);
      } else {
        ASSERT_EQ(map.at(cx, cy), inside ? OccupancyGrid::kFree : OccupancyGrid::kUnknown) << cx << "," << cy;
      }
      free_cells += map.at(cx, cy) == OccupancyGrid::kFree;
    }
  }
  EXPECT_EQ(free_cells, 8 * 20 - 1);
  EXPECT_FALSE(clearUnknownUnderFootprint(map, box, {1.5, 1.5, M_PI / 2}));  // nothing left to clear
}

}  // namespace
}  // namespace wheelchair_nav
