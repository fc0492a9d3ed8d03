#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wheelchair_sim/ray_caster.h"

using wheelchair_sim::ObstacleGrid;
using wheelchair_sim::RayCaster;

namespace {
// A closed rectangular room: walls one cell thick on the border of a
// w x h grid with resolution res, origin at (0, 0).
ObstacleGrid room(int w, int h, double res) {
  std::vector<uint8_t> cells(w * h, 0);
  for (int x = 0; x < w; ++x) cells[x] = cells[(h - 1) * w + x] = 1;
  for (int y = 0; y < h; ++y) cells[y * w] = cells[y * w + w - 1] = 1;
  return ObstacleGrid(w, h, res, 0.0, 0.0, cells);
}

// Reference: march in tiny steps and report the first point inside an obstacle.
double slowCast(const ObstacleGrid& g, double x, double y, double angle, double max_range) {
  const double step = g.resolution() * 1e-4;
  for (double t = 0.0; t <= max_range; t += step) {
    const double px = x + t * std::cos(angle), py = y + t * std::sin(angle);
    const int cx = static_cast<int>(std::floor((px - g.originX()) / g.resolution()));
    const int cy = static_cast<int>(std::floor((py - g.originY()) / g.resolution()));
    if (!g.inside(cx, cy)) return INFINITY;
    if (g.occupied(cx, cy)) return t;
  }
  return INFINITY;
}
// count random boxes of 1 to max_side cells in a w x h grid.
std::vector<uint8_t> randomBoxes(std::mt19937& rng, int w, int h, int count, int max_side) {
  std::vector<uint8_t> cells(w * h, 0);
  for (int k = 0; k < count; ++k) {
    const int bx = rng() % w, by = rng() % h, bw = 1 + rng() % max_side, bh = 1 + rng() % max_side;
    for (int y = by; y < std::min(h, by + bh); ++y)
      for (int x = bx; x < std::min(w, bx + bw); ++x) cells[y * w + x] = 1;
  }
  return cells;
}
}  // namespace

TEST(RayCaster, AnalyticWallsOfARoom) {
  // 10 m x 6 m at 5 cm: inner faces at x = 0.05, 9.95 and y = 0.05, 5.95.
  const ObstacleGrid g = room(200, 120, 0.05);
  const RayCaster caster(g);
  const double x = 3.0, y = 2.0;
  EXPECT_NEAR(caster.cast(x, y, 0.0, 20.0), 9.95 - x, 1e-9);
  EXPECT_NEAR(caster.cast(x, y, M_PI, 20.0), x - 0.05, 1e-9);
  EXPECT_NEAR(caster.cast(x, y, M_PI / 2, 20.0), 5.95 - y, 1e-9);
  EXPECT_NEAR(caster.cast(x, y, -M_PI / 2, 20.0), y - 0.05, 1e-9);
  // Oblique beams onto the right wall: range = (9.95 - x) / cos(a) until the corner.
  for (double a = -0.5; a <= 0.5; a += 0.01) {
    const double expected = (9.95 - x) / std::cos(a);
    const double hit_y = y + expected * std::sin(a);
    if (hit_y <= 0.05 || hit_y >= 5.95) continue;
    EXPECT_NEAR(caster.cast(x, y, a, 20.0), expected, 1e-9) << "angle " << a;
  }
}

TEST(RayCaster, MaxRangeAndOutsideTheGrid) {
  const ObstacleGrid g = room(200, 120, 0.05);
  const RayCaster caster(g);
  EXPECT_TRUE(std::isinf(caster.cast(3.0, 2.0, 0.0, 6.9)));   // wall at 6.95
  EXPECT_NEAR(caster.cast(3.0, 2.0, 0.0, 6.95), 6.95, 1e-9);  // exactly at max range
  // From outside the grid the ray enters and hits the outer face of the wall.
  EXPECT_NEAR(caster.cast(-2.0, 2.0, 0.0, 20.0), 2.0, 1e-9);
  EXPECT_TRUE(std::isinf(caster.cast(-2.0, 2.0, M_PI, 20.0)));
  // A ray starting inside a wall returns 0.
  EXPECT_NEAR(caster.cast(0.02, 2.0, 0.0, 20.0), 0.0, 1e-12);
}

TEST(RayCaster, OpenGridWithoutObstaclesReturnsInfinity) {
  ObstacleGrid g(50, 50, 0.1, 0.0, 0.0, std::vector<uint8_t>(2500, 0));
  RayCaster caster(g);
  for (double a = 0; a < 2 * M_PI; a += 0.1) EXPECT_TRUE(std::isinf(caster.cast(2.5, 2.5, a, 100.0)));
}

TEST(RayCaster, AgreesWithFineMarchingOnRandomClutter) {
  std::mt19937 rng(42);
  const int w = 120, h = 90;
  const ObstacleGrid g(w, h, 0.05, -1.0, -2.0, randomBoxes(rng, w, h, 60, 6));
  const RayCaster caster(g);
  std::uniform_real_distribution<double> ux(-1.0, 5.0), uy(-2.0, 2.5), ua(-M_PI, M_PI);
  int compared = 0;
  for (int k = 0; k < 400; ++k) {
    const double x = ux(rng), y = uy(rng), a = ua(rng);
    if (g.occupiedAt(x, y)) continue;
    const double fast = caster.cast(x, y, a, 8.0);
    const double slow = slowCast(g, x, y, a, 8.0);
    if (std::isinf(slow)) {
      EXPECT_TRUE(std::isinf(fast) || fast > 8.0 - 1e-3) << x << " " << y << " " << a;
    } else {
      EXPECT_NEAR(fast, slow, 1e-4) << x << " " << y << " " << a;
      ++compared;
    }
  }
  EXPECT_GT(compared, 200);
}

TEST(RayCaster, FanGivesEachSingleRayBitForBit) {
  // Each range of a fan must be the one the ray gets alone: from free cells,
  // from inside an obstacle, from outside the grid, stopped by the range
  // while jumping, in fans of any size.
  std::mt19937 rng(7);
  const int w = 220, h = 160;
  // Sparse boxes: long jumps between them.
  const ObstacleGrid g(w, h, 0.05, -1.0, -2.0, randomBoxes(rng, w, h, 25, 8));
  const RayCaster caster(g);
  std::uniform_real_distribution<double> ux(-2.0, 11.0), uy(-3.0, 6.0), ua(-M_PI, M_PI);
  int from_obstacle = 0, from_outside = 0, finite = 0, infinite = 0;
  for (int k = 0; k < 300; ++k) {
    const double x = ux(rng), y = uy(rng);
    const int n = k % 3 == 0 ? 360 : 1 + k % 11;
    const double max_range = k % 2 ? 8.0 : 2.0;
    std::vector<double> dx(n), dy(n), out(n);
    const double a0 = ua(rng);
    for (int i = 0; i < n; ++i) {
      dx[i] = std::cos(a0 + i * 2.0 * M_PI / n);
      dy[i] = std::sin(a0 + i * 2.0 * M_PI / n);
    }
    caster.castFan(x, y, dx.data(), dy.data(), n, max_range, out.data());
    from_obstacle += g.occupiedAt(x, y) ? 1 : 0;
    from_outside += std::isinf(g.clearance(x, y)) && !g.occupiedAt(x, y) ? 1 : 0;
    for (int i = 0; i < n; ++i) {
      const double alone = caster.castDirection(x, y, dx[i], dy[i], max_range);
      ASSERT_EQ(out[i], alone) << x << " " << y << " ray " << i << " of " << n;
      (std::isinf(alone) ? infinite : finite) += 1;
    }
  }
  EXPECT_GT(from_obstacle, 0);
  EXPECT_GT(from_outside, 0);
  EXPECT_GT(finite, 1000);
  EXPECT_GT(infinite, 1000);
}
