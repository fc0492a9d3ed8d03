#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "wheelchair_nav/costmap.h"

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Point2D;
using wheelchair_hw::Polygon;
using wheelchair_hw::Pose2D;
using wheelchair_nav::Costmap;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The costmap_2d formula with the default options (inscribed 0.325 m, inflation 0.55 m, k = 3).
int expectedCost(double d) {
  if (d == 0.0) return 254;
  if (d <= 0.325 + 1e-9) return 253;
  if (d <= 0.55 + 1e-9) return static_cast<int>(252.0 * std::exp(-3.0 * (d - 0.325)));
  return 0;
}

OccupancyGrid freeGrid(int w, int h) { return OccupancyGrid(w, h, 0.05, 0.0, 0.0, OccupancyGrid::kFree); }

void fillRect(OccupancyGrid& g, int x0, int y0, int x1, int y1, int8_t value) {
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) g.set(x, y, value);
  }
}

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

// Whether the segment meets the closed square [x0, x0 + 1] x [y0, y0 + 1] (cells).
bool segmentMeetsSquare(double u0, double v0, double u1, double v1, double x0, double y0) {
  double t0 = 0.0, t1 = 1.0;
  const double du = u1 - u0, dv = v1 - v0;
  const double p[4] = {-du, du, -dv, dv};
  const double q[4] = {u0 - x0, x0 + 1.0 - u0, v0 - y0, y0 + 1.0 - v0};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  return true;
}

// Brute force: the cells whose square meets the footprint (or -1 when it leaves the map).
std::vector<int> coveredCells(const Costmap& cm, const Polygon& footprint, const Pose2D& pose) {
  std::vector<Point2D> world;
  for (const Point2D& v : footprint.vertices()) {
    Point2D p;
    pose.transformPoint(v.x, v.y, p.x, p.y);
    world.push_back(p);
  }
  const Polygon poly(world);
  std::vector<int> cells;
  double x_min = 1e9, x_max = -1e9, y_min = 1e9, y_max = -1e9;
  for (const Point2D& p : world) {
    if (p.x < 0.0 || p.y < 0.0 || p.x >= cm.width() * cm.resolution() || p.y >= cm.height() * cm.resolution()) {
      return {-1};
    }
    x_min = std::min(x_min, p.x);
    x_max = std::max(x_max, p.x);
    y_min = std::min(y_min, p.y);
    y_max = std::max(y_max, p.y);
  }
  // A cell beyond the bounding box (plus one cell) cannot meet the polygon.
  const int cx0 = std::max(0, static_cast<int>(x_min / cm.resolution()) - 1);
  const int cx1 = std::min(cm.width() - 1, static_cast<int>(x_max / cm.resolution()) + 1);
  const int cy0 = std::max(0, static_cast<int>(y_min / cm.resolution()) - 1);
  const int cy1 = std::min(cm.height() - 1, static_cast<int>(y_max / cm.resolution()) + 1);
  for (int cy = cy0; cy <= cy1; ++cy) {
    for (int cx = cx0; cx <= cx1; ++cx) {
      double x, y;
      cm.cellToWorld(cx, cy, x, y);
      bool covered = poly.contains(x, y);
      for (std::size_t a = 0; a < world.size() && !covered; ++a) {
        const Point2D& p = world[a];
        const Point2D& q = world[(a + 1) % world.size()];
        covered = segmentMeetsSquare(p.x / cm.resolution(), p.y / cm.resolution(), q.x / cm.resolution(),
                                     q.y / cm.resolution(), cx, cy);
      }
      if (covered) cells.push_back(static_cast<int>(cm.index(cx, cy)));
    }
  }
  return cells;
}

}  // namespace

TEST(Costmap, RadiiComeFromTheDefaultFootprint) {
  const Costmap cm(freeGrid(20, 20));
  EXPECT_NEAR(cm.inscribedRadius(), 0.325, 1e-12);
  EXPECT_NEAR(cm.circumscribedRadius(), std::hypot(0.7, 0.325), 1e-12);
}

TEST(Costmap, InflationMatchesTheFormulaAtKnownDistances) {
  OccupancyGrid g = freeGrid(120, 60);
  fillRect(g, 40, 0, 40, 59, OccupancyGrid::kOccupied);
  const Costmap cm(g);
  EXPECT_EQ(cm.cost(40, 30), Costmap::kLethal);
  for (int k = 1; k <= 6; ++k) EXPECT_EQ(cm.cost(40 + k, 30), Costmap::kInscribed) << k;
  EXPECT_EQ(cm.cost(47, 30), 233);  // 0.35 m: 252 * exp(-3 * 0.025)
  EXPECT_EQ(cm.cost(51, 30), 128);  // 0.55 m, the inflation radius
  EXPECT_EQ(cm.cost(52, 30), 0);    // beyond it
  for (int k = 0; k <= 30; ++k) {
    EXPECT_EQ(cm.cost(40 + k, 30), expectedCost(k * 0.05)) << k;
    EXPECT_EQ(cm.cost(40 - k, 30), expectedCost(k * 0.05)) << k;
  }
  // Costs fall monotonically away from the wall.
  for (int k = 1; k < 20; ++k) EXPECT_GE(cm.cost(40 + k, 10), cm.cost(41 + k, 10));
}

TEST(Costmap, InflationUsesEuclideanDistance) {
  OccupancyGrid g = freeGrid(100, 100);
  g.set(50, 50, OccupancyGrid::kOccupied);
  const Costmap cm(g);
  EXPECT_EQ(cm.cost(53, 54), Costmap::kInscribed);  // 5 cells = 0.25 m
  EXPECT_EQ(cm.cost(56, 58), 149);                  // 10 cells = 0.5 m
  EXPECT_NEAR(cm.obstacleDistance(56, 58), 0.5, 1e-12);
  EXPECT_EQ(cm.cost(57, 57), expectedCost(7.0 * std::sqrt(2.0) * 0.05));
  EXPECT_EQ(cm.cost(59, 58), 0);  // 0.60 m
  EXPECT_NEAR(cm.obstacleDistance(0, 0), cm.maxObstacleDistance(), 1e-12);
}

TEST(Costmap, InflationEqualsBruteForceOnARandomMap) {
  OccupancyGrid g = freeGrid(70, 60);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> x(0, 69), y(0, 59);
  std::vector<std::pair<int, int>> lethal;
  for (int k = 0; k < 60; ++k) {
    const int cx = x(rng), cy = y(rng);
    g.set(cx, cy, OccupancyGrid::kOccupied);
    lethal.push_back({cx, cy});
  }
  const Costmap cm(g);
  for (int cy = 0; cy < 60; ++cy) {
    for (int cx = 0; cx < 70; ++cx) {
      double best = 1e9;
      for (const auto& l : lethal) best = std::min(best, std::hypot(cx - l.first, cy - l.second));
      ASSERT_EQ(cm.cost(cx, cy), expectedCost(best * 0.05)) << cx << "," << cy;
    }
  }
}

TEST(Costmap, OccupiedThresholdDecidesLethal) {
  OccupancyGrid g = freeGrid(80, 40);
  g.set(20, 20, 64);
  g.set(60, 20, 65);
  const Costmap cm(g);
  EXPECT_EQ(cm.cost(20, 20), 0);
  EXPECT_EQ(cm.cost(60, 20), Costmap::kLethal);
  Costmap::Options o;
  o.occupied_threshold = 50;
  const Costmap strict(g, o);
  EXPECT_EQ(strict.cost(20, 20), Costmap::kLethal);
}

namespace {
// Free on the left, unknown for x >= 60, a wall at x = 58 for y 40..60.
OccupancyGrid halfUnknown() {
  OccupancyGrid g = freeGrid(100, 100);
  fillRect(g, 60, 0, 99, 99, OccupancyGrid::kUnknown);
  fillRect(g, 58, 40, 58, 60, OccupancyGrid::kOccupied);
  return g;
}
}  // namespace

TEST(Costmap, UnknownStaysDistinctByDefault) {
  const Costmap cm(halfUnknown());
  EXPECT_EQ(cm.cost(80, 50), Costmap::kUnknown);
  EXPECT_EQ(cm.cost(60, 50), Costmap::kInscribed);  // 0.1 m from the wall: inflation wins
  EXPECT_EQ(cm.cost(66, 50), Costmap::kUnknown);    // 0.4 m: below inscribed, stays unknown
  EXPECT_EQ(cm.cost(50, 50), expectedCost(0.4));    // free cell, inflated
  EXPECT_EQ(cm.cost(59, 10), 0);                    // unknown does not inflate
}

// For rviz: lethal 100, inscribed 99, inflated scaled into 0..98, unknown -1, on the same grid.
TEST(Costmap, ToOccupancyGridKeepsTheGridAndScalesTheCosts) {
  const Costmap cm(halfUnknown());
  const OccupancyGrid g = cm.toOccupancyGrid();
  EXPECT_EQ(g.width(), cm.width());
  EXPECT_EQ(g.height(), cm.height());
  EXPECT_EQ(g.originX(), cm.originX());
  EXPECT_EQ(g.resolution(), cm.resolution());
  EXPECT_EQ(g.at(58, 50), OccupancyGrid::kOccupied);  // the wall
  EXPECT_EQ(g.at(60, 50), 99);
  EXPECT_EQ(g.at(80, 50), OccupancyGrid::kUnknown);
  EXPECT_EQ(g.at(50, 50), expectedCost(0.4) * 98 / Costmap::kMaxInflated);
  EXPECT_EQ(g.at(59, 10), 0);
}

TEST(Costmap, ACostGridRebuildsTheSameCostmap) {
  // Walls, unknown space and live scan marks, all in one costmap.
  OccupancyGrid g = halfUnknown();
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> x(0, 99), y(0, 99), v(0, 100);
  for (int k = 0; k < 80; ++k) g.set(x(rng), y(rng), static_cast<int8_t>(v(rng)));
  Costmap cm(g);
  cm.markPoints({{1.0, 4.0}, {2.2, 0.7}});
  const OccupancyGrid cost_grid = cm.toOccupancyGrid();
  const OccupancyGrid map = Costmap::mapFromCostGrid(cost_grid);
  EXPECT_EQ(map.width(), cm.width());
  EXPECT_EQ(map.originY(), cm.originY());
  const Costmap again(map);
  ASSERT_EQ(again.costs().size(), cm.costs().size());
  std::size_t lethal = 0, unknown = 0;
  for (std::size_t i = 0; i < cm.costs().size(); ++i) {
    ASSERT_EQ(again.costs()[i], cm.costs()[i]) << "cell " << i;
    lethal += cm.costs()[i] == Costmap::kLethal;
    unknown += cm.costs()[i] == Costmap::kUnknown;
  }
  EXPECT_GT(lethal, 40u);
  EXPECT_GT(unknown, 1000u);
}

TEST(Costmap, CellsUnderTheFootprintAreClearedAndTheMapPutsThemBack) {
  OccupancyGrid g = freeGrid(100, 100);
  fillRect(g, 0, 60, 99, 99, OccupancyGrid::kUnknown);  // unknown from y = 3 m
  g.set(50, 52, OccupancyGrid::kOccupied);               // a map error under the chair
  Costmap cm(g);
  // The chair at (2.5, 2.9) facing +y: its footprint reaches into the unknown part.
  const wheelchair_hw::Pose2D pose{2.5, 2.9, M_PI / 2};
  cm.markPoints({{2.45, 2.75}});  // a scan mark under it as well
  ASSERT_TRUE(cm.footprintInCollision(pose));
  const int cleared = cm.clearFootprint(pose);
  EXPECT_GT(cleared, 2);
  EXPECT_FALSE(cm.footprintInCollision(pose));
  int inside = 0;
  const wheelchair_hw::Polygon& fp = cm.options().footprint;
  for (int cy = 0; cy < 100; ++cy) {
    for (int cx = 0; cx < 100; ++cx) {
      double x, y;
      cm.cellToWorld(cx, cy, x, y);
      // In base_link, facing +y: x_b = y - 2.9, y_b = -(x - 2.5).
      if (!fp.contains(y - pose.y, -(x - pose.x))) continue;
      ++inside;
      ASSERT_NE(cm.cost(cx, cy), Costmap::kLethal) << cx << "," << cy;
      ASSERT_NE(cm.cost(cx, cy), Costmap::kUnknown) << cx << "," << cy;
    }
  }
  EXPECT_GT(inside, 200);
  EXPECT_EQ(cm.cost(50, 80), Costmap::kUnknown);  // beyond the footprint: as it was
  EXPECT_EQ(cm.clearFootprint(pose), 0);          // nothing left to clear
  // The next map still has the error: it is back until cleared again.
  cm.setMap(g);
  EXPECT_EQ(cm.cost(50, 52), Costmap::kLethal);
  EXPECT_EQ(cm.clearFootprint({std::nan(""), 0.0, 0.0}), 0);
  EXPECT_EQ(cm.clearFootprint({-50.0, -50.0, 0.0}), 0);  // off the map
}

TEST(Costmap, ARecoveringChairClearsTheCellsItsEdgeTouches) {
  OccupancyGrid g = freeGrid(100, 100);
  fillRect(g, 40, 57, 60, 57, OccupancyGrid::kOccupied);  // a wall along row 57: y 2.85..2.90, centres 2.875
  Costmap cm(g);
  // The chair's left side at y = 2.53 + 0.325 = 2.855: inside row 57, short of its centres.
  const wheelchair_hw::Pose2D touching{2.5, 2.53, 0.0};
  ASSERT_TRUE(cm.footprintInCollision(touching));
  EXPECT_EQ(cm.clearFootprint(touching), 0);  // no centre under the chair
  EXPECT_TRUE(cm.footprintInCollision(touching));
  EXPECT_GT(cm.clearFootprint(touching, true), 0);
  EXPECT_FALSE(cm.footprintInCollision(touching));
  cm.setMap(g);  // the next map puts it back
  EXPECT_TRUE(cm.footprintInCollision(touching));
}

TEST(Costmap, UnknownCanBeLethal) {
  Costmap::Options o;
  o.unknown_as = Costmap::UnknownAs::kLethal;
  const Costmap cm(halfUnknown(), o);
  EXPECT_EQ(cm.cost(80, 50), Costmap::kLethal);
  EXPECT_EQ(cm.cost(59, 10), Costmap::kInscribed);
  EXPECT_EQ(cm.cost(50, 10), expectedCost(0.5));
}

TEST(Costmap, UnknownCanBeFreeWithACost) {
  Costmap::Options o;
  o.unknown_as = Costmap::UnknownAs::kCost;
  o.unknown_cost = 100;
  const Costmap cm(halfUnknown(), o);
  EXPECT_EQ(cm.cost(80, 50), 100);
  EXPECT_EQ(cm.cost(60, 50), Costmap::kInscribed);
  EXPECT_EQ(cm.cost(66, 50), expectedCost(0.4));  // the inflation cost when higher
  EXPECT_EQ(cm.cost(59, 10), 0);
}

TEST(Costmap, ScanPointsAreMarkedAndCleared) {
  Costmap cm(freeGrid(100, 100));
  cm.markPoints({{2.025, 2.025}, {kNaN, 1.0}, {-5.0, 1.0}, {1e300, 1.0}});
  EXPECT_EQ(cm.cost(40, 40), Costmap::kLethal);
  EXPECT_EQ(cm.cost(45, 40), Costmap::kInscribed);
  EXPECT_EQ(cm.cost(48, 40), expectedCost(0.4));
  cm.clearScans();
  EXPECT_EQ(cm.cost(40, 40), 0);
  EXPECT_EQ(cm.cost(45, 40), 0);
  for (uint8_t c : cm.costs()) ASSERT_EQ(c, 0);
}

TEST(Costmap, ReplaceObservationsDropsTheOldOnes) {
  Costmap cm(freeGrid(100, 100));
  Costmap::Observation a{{0.525, 2.025}, {{2.025, 2.025}}, {}};
  Costmap::Observation b{{0.525, 2.025}, {{2.025, 3.025}}, {}};
  cm.replaceObservations({a});
  EXPECT_EQ(cm.cost(40, 40), Costmap::kLethal);
  cm.replaceObservations({b});
  EXPECT_EQ(cm.cost(40, 40), 0);
  EXPECT_EQ(cm.cost(40, 60), Costmap::kLethal);
}

TEST(Costmap, RaysClearLiveMarksButNotTheMap) {
  OccupancyGrid g = freeGrid(100, 100);
  g.set(30, 40, OccupancyGrid::kOccupied);
  Costmap cm(g);
  const Point2D origin{0.525, 2.025};
  cm.addObservation({origin, {{2.025, 2.025}}, {}});
  EXPECT_EQ(cm.cost(40, 40), Costmap::kLethal);
  // A return farther along the same bearing: the beam passed through (40, 40).
  cm.addObservation({origin, {{3.025, 2.025}}, {}});
  EXPECT_EQ(cm.cost(40, 40), expectedCost(0.5));  // only the map's wall at (30, 40) is left near it
  EXPECT_EQ(cm.cost(60, 40), Costmap::kLethal);
  EXPECT_EQ(cm.cost(30, 40), Costmap::kLethal);  // the SLAM map is not cleared
  // A no-return beam clears up to its end.
  cm.addObservation({origin, {}, {{3.3, 2.025}}});
  EXPECT_EQ(cm.cost(60, 40), 0);
}

TEST(Costmap, RaytraceAndObstacleRangesLimitTheUpdate) {
  Costmap::Options o;
  o.raytrace_range = 1.0;
  Costmap cm(freeGrid(100, 100), o);
  const Point2D origin{0.525, 2.025};
  cm.markPoints({{2.025, 2.025}});
  cm.addObservation({origin, {{2.925, 2.025}}, {}});
  EXPECT_EQ(cm.cost(40, 40), Costmap::kLethal);  // 1.5 m from the sensor: out of ray reach
  EXPECT_EQ(cm.cost(58, 40), Costmap::kLethal);  // 2.4 m: within obstacle_range
  cm.addObservation({origin, {{4.025, 2.025}}, {}});
  EXPECT_EQ(cm.cost(80, 40), 0);  // 3.5 m: beyond obstacle_range
  cm.addObservation({origin, {{0.925, 2.025}}, {}});
  EXPECT_EQ(cm.cost(18, 40), Costmap::kLethal);
  cm.addObservation({origin, {}, {{2.0, 2.025}}});  // clears only up to 1.0 m
  EXPECT_EQ(cm.cost(18, 40), 0);
  EXPECT_EQ(cm.cost(40, 40), Costmap::kLethal);
  EXPECT_THROW(cm.addObservation({{kNaN, 0.0}, {{1.0, 1.0}}, {}}), std::invalid_argument);
}

TEST(Costmap, ObservationFromScanUsesTheMount) {
  wheelchair_hw::Scan scan;
  scan.mount.x = 0.3;
  scan.mount.min_range = 0.15;
  scan.mount.max_range = 10.0;
  scan.angle_min = -M_PI / 2;
  scan.angle_increment = M_PI / 2;
  const float inf = std::numeric_limits<float>::infinity();
  scan.ranges = {1.0f, 2.0f, inf, std::numeric_limits<float>::quiet_NaN(), 0.05f};
  const Costmap::Observation obs = Costmap::observationFromScan(Pose2D(2.0, 3.0, M_PI / 2), scan);
  EXPECT_NEAR(obs.origin.x, 2.0, 1e-12);
  EXPECT_NEAR(obs.origin.y, 3.3, 1e-12);
  ASSERT_EQ(obs.hits.size(), 2u);
  EXPECT_NEAR(obs.hits[0].x, 3.0, 1e-6);
  EXPECT_NEAR(obs.hits[0].y, 3.3, 1e-6);
  EXPECT_NEAR(obs.hits[1].x, 2.0, 1e-6);
  EXPECT_NEAR(obs.hits[1].y, 5.3, 1e-6);
  ASSERT_EQ(obs.misses.size(), 1u);
  EXPECT_NEAR(obs.misses[0].x, -8.0, 1e-6);
  EXPECT_NEAR(obs.misses[0].y, 3.3, 1e-6);
  EXPECT_THROW(Costmap::observationFromScan(Pose2D(kNaN, 0.0, 0.0), scan), std::invalid_argument);
}

TEST(Costmap, SetMapUpdatesInPlaceOrRebuilds) {
  OccupancyGrid g = freeGrid(100, 100);
  Costmap cm(g);
  cm.markPoints({{1.025, 1.025}});
  fillRect(g, 70, 0, 70, 99, OccupancyGrid::kOccupied);
  cm.setMap(g);
  EXPECT_EQ(cm.cost(70, 50), Costmap::kLethal);
  EXPECT_EQ(cm.cost(75, 50), Costmap::kInscribed);
  EXPECT_EQ(cm.cost(20, 20), Costmap::kLethal);  // live marks stay
  fillRect(g, 70, 0, 70, 99, OccupancyGrid::kFree);
  cm.setMap(g);
  EXPECT_EQ(cm.cost(75, 50), 0);
  const OccupancyGrid bigger(120, 100, 0.05, 0.0, 0.0, OccupancyGrid::kFree);
  cm.setMap(bigger);
  EXPECT_EQ(cm.width(), 120);
  EXPECT_EQ(cm.cost(20, 20), 0);  // a new geometry drops the live marks
}

TEST(Costmap, IncrementalUpdatesEqualAFreshBuild) {
  OccupancyGrid g = freeGrid(90, 80);
  fillRect(g, 50, 0, 89, 20, OccupancyGrid::kUnknown);
  Costmap cm(g);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(0.0, 4.5), y(0.0, 4.0);
  std::uniform_int_distribution<int> cell_x(0, 89), cell_y(0, 79);
  std::set<std::pair<int, int>> marked;
  for (int round = 0; round < 30; ++round) {
    if (round % 7 == 6) {
      cm.clearScans();
      marked.clear();
    } else if (round % 5 == 4) {
      g.set(cell_x(rng), cell_y(rng), OccupancyGrid::kOccupied);
      g.set(cell_x(rng), cell_y(rng), OccupancyGrid::kFree);
      cm.setMap(g);
    } else {
      std::vector<Point2D> points;
      for (int k = 0; k < 4; ++k) points.push_back({x(rng), y(rng)});
      cm.markPoints(points);
      for (const Point2D& p : points) {
        int cx, cy;
        ASSERT_TRUE(cm.worldToCell(p.x, p.y, cx, cy));
        marked.insert({cx, cy});
      }
    }
    OccupancyGrid baked = g;
    for (const auto& m : marked) baked.set(m.first, m.second, OccupancyGrid::kOccupied);
    const Costmap fresh(baked);
    ASSERT_EQ(cm.costs(), fresh.costs()) << "round " << round;
  }
}

TEST(Costmap, FootprintTouchesAWallOnlyWhenItReachesIt) {
  OccupancyGrid g = freeGrid(120, 120);
  fillRect(g, 80, 0, 119, 119, OccupancyGrid::kOccupied);  // x >= 4.0 m
  const Costmap cm(g);
  EXPECT_FALSE(cm.footprintInCollision(Pose2D(3.28, 2.0, 0.0)));  // front at 3.98
  EXPECT_TRUE(cm.footprintInCollision(Pose2D(3.32, 2.0, 0.0)));   // front at 4.02
  EXPECT_EQ(cm.footprintCost(Pose2D(3.28, 2.0, 0.0)), Costmap::kInscribed);
  EXPECT_EQ(cm.footprintCost(Pose2D(3.32, 2.0, 0.0)), Costmap::kLethal);
  EXPECT_EQ(cm.footprintCost(Pose2D(1.0, 2.0, 0.0)), 0);
  // Backwards: the rear (0.5 m) faces the wall.
  EXPECT_FALSE(cm.footprintInCollision(Pose2D(3.48, 2.0, M_PI)));
  EXPECT_TRUE(cm.footprintInCollision(Pose2D(3.52, 2.0, M_PI)));
  // 45 degrees: the front-right corner reaches (0.7 + 0.325) / sqrt(2) ahead.
  const double reach = (0.7 + 0.325) / std::sqrt(2.0);
  EXPECT_FALSE(cm.footprintInCollision(Pose2D(4.0 - reach - 0.02, 2.0, M_PI / 4)));
  EXPECT_TRUE(cm.footprintInCollision(Pose2D(4.0 - reach + 0.02, 2.0, M_PI / 4)));
  // Sideways the chair is only 0.325 m wide.
  EXPECT_FALSE(cm.footprintInCollision(Pose2D(3.65, 2.0, M_PI / 2)));
  EXPECT_TRUE(cm.footprintInCollision(Pose2D(3.69, 2.0, M_PI / 2)));
}

TEST(Costmap, RotatedFootprintAgainstAWallAbove) {
  OccupancyGrid g = freeGrid(120, 120);
  fillRect(g, 0, 80, 119, 119, OccupancyGrid::kOccupied);  // y >= 4.0 m
  const Costmap cm(g);
  EXPECT_FALSE(cm.footprintInCollision(Pose2D(2.0, 3.28, M_PI / 2)));
  EXPECT_TRUE(cm.footprintInCollision(Pose2D(2.0, 3.32, M_PI / 2)));
  EXPECT_FALSE(cm.footprintInCollision(Pose2D(2.0, 3.65, 0.0)));
  EXPECT_TRUE(cm.footprintInCollision(Pose2D(2.0, 3.69, 0.0)));
}

TEST(Costmap, FootprintOffTheMapOrNotFiniteIsInCollision) {
  const Costmap cm(freeGrid(100, 100));
  EXPECT_FALSE(cm.footprintInCollision(Pose2D(2.5, 2.5, 0.3)));
  EXPECT_TRUE(cm.footprintInCollision(Pose2D(0.2, 2.5, 0.0)));  // the rear leaves the map
  EXPECT_TRUE(cm.footprintInCollision(Pose2D(-3.0, 2.5, 0.0)));
  EXPECT_TRUE(cm.footprintInCollision(Pose2D(kNaN, 2.5, 0.0)));
  EXPECT_TRUE(cm.footprintInCollision(Pose2D(2.5, 2.5, kNaN)));
  EXPECT_EQ(cm.footprintCost(Pose2D(2.5, 2.5, kNaN)), Costmap::kLethal);
  EXPECT_EQ(cm.footprintCost(Pose2D(4.9, 2.5, 0.0)), Costmap::kLethal);
}

TEST(Costmap, FootprintChecksEqualBruteForce) {
  OccupancyGrid g = freeGrid(120, 100);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> cx(0, 119), cy(0, 99);
  for (int k = 0; k < 40; ++k) g.set(cx(rng), cy(rng), OccupancyGrid::kOccupied);
  fillRect(g, 10, 40, 30, 41, OccupancyGrid::kOccupied);
  fillRect(g, 50, 20, 60, 30, OccupancyGrid::kUnknown);
  Costmap::Options o;
  // A non-convex footprint (a U) gives the scanline four crossings.
  o.footprint = Polygon({{-0.5, -0.3}, {0.6, -0.3}, {0.6, 0.4}, {0.35, 0.4}, {0.35, 0.05}, {-0.25, 0.05},
                         {-0.25, 0.4}, {-0.5, 0.4}});
  const Costmap u_shape(g, o);
  const Costmap chair(g);
  std::uniform_real_distribution<double> x(-0.3, 6.3), y(-0.3, 5.3), theta(-M_PI, M_PI);
  int collisions = 0, free = 0;
  for (int k = 0; k < 1500; ++k) {
    const Pose2D pose(x(rng), y(rng), theta(rng));
    for (const Costmap* cm : {&chair, &u_shape}) {
      const std::vector<int> cells = coveredCells(*cm, cm->options().footprint, pose);
      bool lethal = cells.size() == 1 && cells[0] == -1;
      bool unknown = false;
      int worst = 0;
      for (int i : cells) {
        if (i < 0) continue;
        const int c = cm->costs()[static_cast<std::size_t>(i)];
        if (c == Costmap::kLethal) lethal = true;
        else if (c == Costmap::kUnknown) unknown = true;
        else worst = std::max(worst, c);
      }
      ASSERT_EQ(cm->footprintInCollision(pose), lethal) << pose.x << " " << pose.y << " " << pose.theta;
      const int expected = lethal ? Costmap::kLethal : (unknown ? Costmap::kUnknown : worst);
      ASSERT_EQ(cm->footprintCost(pose), expected) << pose.x << " " << pose.y << " " << pose.theta;
      (lethal ? collisions : free)++;
    }
  }
  EXPECT_GT(collisions, 500);
  EXPECT_GT(free, 500);
}

TEST(Costmap, CellConversionsRejectBadPoints) {
  const Costmap cm(OccupancyGrid(40, 20, 0.1, -1.0, 2.0, OccupancyGrid::kFree));
  int cx = -7, cy = -7;
  EXPECT_TRUE(cm.worldToCell(-0.95, 2.05, cx, cy));
  EXPECT_EQ(cx, 0);
  EXPECT_EQ(cy, 0);
  EXPECT_TRUE(cm.worldToCell(2.99, 3.99, cx, cy));
  EXPECT_EQ(cx, 39);
  EXPECT_EQ(cy, 19);
  EXPECT_FALSE(cm.worldToCell(3.0, 3.0, cx, cy));
  EXPECT_FALSE(cm.worldToCell(kNaN, 3.0, cx, cy));
  EXPECT_FALSE(cm.worldToCell(1e300, 3.0, cx, cy));
  double x, y;
  cm.cellToWorld(0, 0, x, y);
  EXPECT_NEAR(x, -0.95, 1e-12);
  EXPECT_NEAR(y, 2.05, 1e-12);
  EXPECT_EQ(cm.cost(-1, 0), Costmap::kLethal);
  EXPECT_EQ(cm.costAt(kNaN, 0.0), Costmap::kLethal);
  EXPECT_EQ(cm.costAt(1.0, 3.0), 0);
}

TEST(Costmap, BadInputGivesClearErrors) {
  EXPECT_NE(errorOf([] { Costmap cm{OccupancyGrid()}; }).find("empty"), std::string::npos);
  OccupancyGrid broken = freeGrid(10, 10);
  broken.cells().resize(5);
  EXPECT_NE(errorOf([&] { Costmap cm{broken}; }).find("cells"), std::string::npos);
  const OccupancyGrid g = freeGrid(10, 10);
  auto withOption = [&](auto change) {
    Costmap::Options o;
    change(o);
    return errorOf([&] { Costmap cm(g, o); });
  };
  EXPECT_NE(withOption([](Costmap::Options& o) { o.occupied_threshold = 0; }).find("occupied_threshold"),
            std::string::npos);
  EXPECT_NE(withOption([](Costmap::Options& o) { o.inflation_radius = -1.0; }).find("inflation_radius"),
            std::string::npos);
  EXPECT_NE(withOption([](Costmap::Options& o) { o.cost_scaling_factor = kNaN; }).find("cost_scaling_factor"),
            std::string::npos);
  EXPECT_NE(withOption([](Costmap::Options& o) { o.unknown_cost = 253; }).find("unknown_cost"), std::string::npos);
  EXPECT_NE(withOption([](Costmap::Options& o) { o.footprint = Polygon({{0, 0}, {1, 0}}); }).find("footprint"),
            std::string::npos);
  EXPECT_NE(withOption([](Costmap::Options& o) {
              o.footprint = Polygon({{1, -1}, {2, -1}, {2, 1}, {1, 1}});
            }).find("origin"),
            std::string::npos);
  EXPECT_NE(withOption([](Costmap::Options& o) { o.raytrace_range = kNaN; }).find("raytrace_range"),
            std::string::npos);
}
