#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "wheelchair_sim/obstacle_grid.h"

using wheelchair_sim::ObstacleGrid;

TEST(ObstacleGrid, DistanceFieldMatchesBruteForce) {
  std::mt19937 rng(7);
  const int w = 37, h = 23;
  std::vector<uint8_t> cells(w * h, 0);
  for (auto& c : cells) c = (rng() % 17) == 0;
  ObstacleGrid g(w, h, 0.05, -1.0, 2.0, cells);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double best = std::numeric_limits<double>::infinity();
      for (int oy = 0; oy < h; ++oy)
        for (int ox = 0; ox < w; ++ox)
          if (cells[oy * w + ox]) best = std::min(best, std::hypot(ox - x, oy - y));
      ASSERT_NEAR(g.distance(x, y), best, 1e-4) << x << "," << y;
    }
  }
}

TEST(ObstacleGrid, EmptyGridIsInfinitelyFar) {
  ObstacleGrid g(5, 4, 0.1, 0.0, 0.0, std::vector<uint8_t>(20, 0));
  EXPECT_TRUE(std::isinf(g.distance(2, 2)));
  EXPECT_TRUE(std::isinf(g.clearance(0.25, 0.25)));
}

TEST(ObstacleGrid, ThresholdsAnOccupancyGrid) {
  wheelchair_hw::OccupancyGrid grid(3, 1, 1.0, 0.0, 0.0);
  grid.set(0, 0, 100);
  grid.set(1, 0, 49);
  grid.set(2, 0, -1);
  ObstacleGrid g(grid, ObstacleGrid::Unknown::kFree);
  EXPECT_TRUE(g.occupied(0, 0));
  EXPECT_FALSE(g.occupied(1, 0));
  EXPECT_FALSE(g.occupied(2, 0));
  EXPECT_TRUE(g.occupiedAt(0.5, 0.5));
  EXPECT_FALSE(g.occupiedAt(-0.5, 0.5));
  EXPECT_NEAR(g.clearance(2.5, 0.5), 2.0, 1e-6);
}

TEST(ObstacleGrid, UnknownCellsAreObstaclesByDefault) {
  wheelchair_hw::OccupancyGrid grid(4, 1, 1.0, 0.0, 0.0);
  grid.set(0, 0, 0);
  grid.set(1, 0, 0);
  grid.set(2, 0, -1);
  grid.set(3, 0, 0);
  ObstacleGrid g(grid);
  EXPECT_FALSE(g.occupied(1, 0));
  EXPECT_TRUE(g.occupied(2, 0));
  EXPECT_NEAR(g.clearance(0.5, 0.5), 2.0, 1e-6);
  EXPECT_NEAR(g.clearance(3.5, 0.5), 1.0, 1e-6);
}
