// Unit tests of the shared map core: TileGrid, grid rays, OccupancyMap,
// DistanceField, ScanMatcher.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "slam_plugins/distance_field.h"
#include "slam_plugins/grid_ray.h"
#include "slam_plugins/likelihood_field_map.h"
#include "slam_plugins/occupancy_map.h"
#include "slam_plugins/scan_matcher.h"
#include "slam_plugins/tile_grid.h"

using namespace slam_plugins;
using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;

// ---------------------------------------------------------------- TileGrid

TEST(TileGrid, ReadsBackgroundUntilWrittenAndGrowsInEveryDirection) {
  TileGrid<int> g(7);
  EXPECT_EQ(g.get(0, 0), 7);
  EXPECT_EQ(g.get(-1000, 5000), 7);
  EXPECT_TRUE(g.empty());
  g.set(3, 4, 1);
  g.set(-1, -1, 2);        // tile (-1, -1)
  g.set(-5000, 300, 3);    // far left
  g.set(4000, -7000, 4);   // far right and down
  EXPECT_EQ(g.get(3, 4), 1);
  EXPECT_EQ(g.get(-1, -1), 2);
  EXPECT_EQ(g.get(-5000, 300), 3);
  EXPECT_EQ(g.get(4000, -7000), 4);
  EXPECT_EQ(g.get(-1, 0), 7);  // tile (-1, 0): absent
  EXPECT_EQ(g.get(0, -1), 7);
  EXPECT_EQ(g.tileCount(), 4u);
  CellIndex lo, hi;
  ASSERT_TRUE(g.cellBounds(lo, hi));
  EXPECT_LE(lo.x, -5000);
  EXPECT_LE(lo.y, -7000);
  EXPECT_GE(hi.x, 4000);
  EXPECT_GE(hi.y, 300);
  // Floor division for negative coordinates.
  EXPECT_EQ(TileGrid<int>::tileOf(-1), -1);
  EXPECT_EQ(TileGrid<int>::tileOf(-32), -1);
  EXPECT_EQ(TileGrid<int>::tileOf(-33), -2);
  EXPECT_EQ(TileGrid<int>::tileOf(31), 0);
}

TEST(TileGrid, CopiesShareTilesUntilWritten) {
  TileGrid<float> a(0.0f);
  for (int i = 0; i < 100; ++i) a.set(i, 2 * i, static_cast<float>(i));
  const std::size_t tiles = a.tileCount();
  TileGrid<float> b = a;
  EXPECT_EQ(b.tileCount(), tiles);
  EXPECT_EQ(a.sharedTileCount(), tiles);
  EXPECT_TRUE(a.sharesTileWith(b, 0, 0));
  // Reading never un-shares.
  EXPECT_EQ(b.get(10, 20), 10.0f);
  EXPECT_TRUE(a.sharesTileWith(b, 0, 0));
  // Writing to b clones only the written tile; a keeps its value.
  b.set(10, 20, -1.0f);
  EXPECT_EQ(b.get(10, 20), -1.0f);
  EXPECT_EQ(a.get(10, 20), 10.0f);
  EXPECT_FALSE(a.sharesTileWith(b, 0, 0));
  EXPECT_EQ(a.sharedTileCount(), tiles - 1);
  EXPECT_TRUE(a.sharesTileWith(b, 1, 3));
  // The other direction.
  a.set(99, 198, 5.0f);
  EXPECT_EQ(b.get(99, 198), 99.0f);
  // Memory is split among the sharers: together about one grid's worth plus the clones.
  EXPECT_LT(a.memoryBytes() + b.memoryBytes(), 2 * tiles * sizeof(TileGrid<float>::Tile));
  // A new tile in b is b's alone.
  b.set(-300, -300, 1.0f);
  EXPECT_EQ(a.get(-300, -300), 0.0f);
}

// ---------------------------------------------------------------- grid ray

TEST(GridRay, VisitsEveryCrossedCellOnceInOrder) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double x0 = u(rng), y0 = u(rng);
    double x1 = u(rng), y1 = u(rng);
    if (trial % 10 == 0) x1 = x0;  // vertical
    if (trial % 10 == 1) y1 = y0;  // horizontal
    std::vector<std::pair<int, int>> cells;
    traceGridRay(x0, y0, x1, y1, true, [&](int x, int y) { cells.emplace_back(x, y); });
    ASSERT_FALSE(cells.empty());
    EXPECT_EQ(cells.front(), std::make_pair(int(std::floor(x0)), int(std::floor(y0))));
    EXPECT_EQ(cells.back(), std::make_pair(int(std::floor(x1)), int(std::floor(y1))));
    std::set<std::pair<int, int>> unique(cells.begin(), cells.end());
    EXPECT_EQ(unique.size(), cells.size());
    for (std::size_t i = 1; i < cells.size(); ++i) {
      const int d = std::abs(cells[i].first - cells[i - 1].first) + std::abs(cells[i].second - cells[i - 1].second);
      ASSERT_EQ(d, 1) << "cells must be 4-connected";
    }
    // Every densely sampled point of the segment lies in a visited cell.
    for (int k = 0; k <= 400; ++k) {
      const double t = k / 400.0;
      const double px = x0 + t * (x1 - x0), py = y0 + t * (y1 - y0);
      const auto c = std::make_pair(int(std::floor(px)), int(std::floor(py)));
      // Points within 1e-9 of a cell border may land on either side.
      const bool near_border = std::fabs(px - std::round(px)) < 1e-9 || std::fabs(py - std::round(py)) < 1e-9;
      if (!near_border) {
        EXPECT_TRUE(unique.count(c)) << "trial " << trial;
      }
    }
    // Without the end cell: one fewer.
    int n = traceGridRay(x0, y0, x1, y1, false, [](int, int) {});
    EXPECT_EQ(n + 1, static_cast<int>(cells.size()));
  }
}

// ---------------------------------------------------------------- OccupancyMap

namespace {
PointCloud oneGroup(const std::vector<Point2D>& hits, const std::vector<Point2D>& misses = {}) {
  PointCloud c;
  PointCloud::Group g;
  g.hits = hits;
  g.misses = misses;
  c.groups.push_back(g);
  return c;
}
}  // namespace

TEST(OccupancyMap, BeamClearsItsPathAndMarksItsEndpoint) {
  OccupancyMap::Options o;
  o.resolution = 0.1;
  OccupancyMap m(o);
  std::vector<CellChange> changes;
  // Sensor at base_link (1.05, 0.05) facing +x, hit at 1 m ahead.
  PointCloud c = oneGroup({{1.0, 0.0}}, {{0.0, 2.0}});
  c.groups[0].origin = {0.0, 0.0, 0.0};
  m.insert(c, {1.05, 0.05, 0.0}, &changes);
  // Hit at (2.05, 0.05): cell (20, 0).
  EXPECT_NEAR(m.logOdds({20, 0}), 0.85, 1e-6);
  EXPECT_TRUE(m.occupied({20, 0}));
  for (int x = 10; x < 20; ++x) EXPECT_NEAR(m.logOdds({x, 0}), -0.4, 1e-6) << x;
  EXPECT_FALSE(m.observed({21, 0}));
  // The miss: from (1.05, 0.05) to (1.05, 2.05), its end cell included.
  for (int y = 1; y <= 20; ++y) EXPECT_NEAR(m.logOdds({10, y}), -0.4, 1e-6) << y;
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].cell, (CellIndex{20, 0}));
  EXPECT_TRUE(changes[0].occupied);
  // Misses clamp; a repeated miss through the wall cell frees it after enough scans.
  for (int k = 0; k < 20; ++k) m.insert(oneGroup({}, {{3.0, 0.0}}), {1.05, 0.05, 0.0}, &changes);
  EXPECT_NEAR(m.logOdds({12, 0}), -2.0, 1e-6);
  EXPECT_FALSE(m.occupied({20, 0}));
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_FALSE(changes[1].occupied);
}

TEST(OccupancyMap, HitWinsOverMissInOneScanAndEachCellUpdatesOnce) {
  OccupancyMap::Options o;
  o.resolution = 0.1;
  OccupancyMap m(o);
  // Two beams: one ends in cell (10, 0), the other passes through it to (2.05, 0.05).
  m.insert(oneGroup({{1.05, 0.05}, {2.05, 0.05}}), {0.0, 0.0, 0.0});
  EXPECT_NEAR(m.logOdds({10, 0}), 0.85, 1e-6);
  EXPECT_NEAR(m.logOdds({20, 0}), 0.85, 1e-6);
  // Cells crossed by both beams got one miss, not two.
  EXPECT_NEAR(m.logOdds({5, 0}), -0.4, 1e-6);
  // Clamped at max.
  for (int k = 0; k < 10; ++k) m.insert(oneGroup({{1.05, 0.05}}), {0.0, 0.0, 0.0});
  EXPECT_NEAR(m.logOdds({10, 0}), 3.5, 1e-6);
}

TEST(OccupancyMap, ExportsTrinaryAndProbabilityGrids) {
  OccupancyMap::Options o;
  o.resolution = 0.1;
  OccupancyMap m(o);
  m.insert(oneGroup({{1.05, 0.05}}), {-0.5, -0.5, 0.0});  // sensor at (-0.5,-0.5) → hit (0.55,-0.45)
  const OccupancyGrid t = m.toOccupancyGrid(OccupancyMap::Export::kTrinary, 0);
  int cx, cy;
  ASSERT_TRUE(t.cellOf(0.55, -0.45, cx, cy));
  EXPECT_EQ(t.at(cx, cy), OccupancyGrid::kOccupied);
  ASSERT_TRUE(t.cellOf(0.0, -0.45, cx, cy));
  EXPECT_EQ(t.at(cx, cy), OccupancyGrid::kFree);
  EXPECT_NEAR(t.originX(), -0.5, 1e-9);
  EXPECT_NEAR(t.originY(), -0.5, 1e-9);
  EXPECT_EQ(t.width(), 11);
  EXPECT_EQ(t.height(), 1);
  const OccupancyGrid p = m.toOccupancyGrid(OccupancyMap::Export::kProbability, 2);
  ASSERT_TRUE(p.cellOf(0.55, -0.45, cx, cy));
  EXPECT_EQ(p.at(cx, cy), 70);  // p = 1 / (1 + e^-0.85)
  ASSERT_TRUE(p.cellOf(0.0, -0.45, cx, cy));
  EXPECT_EQ(p.at(cx, cy), 40);
  ASSERT_TRUE(p.cellOf(0.0, -0.3, cx, cy));
  EXPECT_EQ(p.at(cx, cy), OccupancyGrid::kUnknown);  // the margin
}

// ---------------------------------------------------------------- DistanceField

namespace {
// Exact distance (cells) from c to the nearest of `obstacles`, capped.
double bruteForce(const std::set<std::pair<int, int>>& obstacles, int x, int y, double cap) {
  double best = cap;
  for (const auto& o : obstacles) best = std::min(best, std::hypot(o.first - x, o.second - y));
  return best;
}
}  // namespace

TEST(DistanceField, MatchesBruteForceAfterInsertsAndRemovals) {
  const double res = 0.05;
  DistanceField f(DistanceField::Options{res, 0.5});  // 10 cells
  const double cap = 10.0;
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> coord(-40, 40);
  std::set<std::pair<int, int>> obstacles;
  double worst = 0.0;
  for (int round = 0; round < 12; ++round) {
    // Add a few random cells and a random wall; remove some existing ones.
    for (int k = 0; k < 15; ++k) {
      const int x = coord(rng), y = coord(rng);
      obstacles.insert({x, y});
      f.addObstacle({x, y});
    }
    const int wx = coord(rng), wy = coord(rng);
    for (int k = 0; k < 20; ++k) {
      obstacles.insert({wx + k, wy + k / 3});
      f.addObstacle({wx + k, wy + k / 3});
    }
    std::vector<std::pair<int, int>> all(obstacles.begin(), obstacles.end());
    std::shuffle(all.begin(), all.end(), rng);
    for (std::size_t k = 0; k < all.size() / 3; ++k) {
      obstacles.erase(all[k]);
      f.removeObstacle({all[k].first, all[k].second});
    }
    // A re-added cell in the same batch stays.
    if (!all.empty()) {
      obstacles.insert(all[0]);
      f.addObstacle({all[0].first, all[0].second});
    }
    f.update();
    for (int y = -55; y <= 55; ++y) {
      for (int x = -55; x <= 55; ++x) {
        const double want = bruteForce(obstacles, x, y, cap) * res;
        const double got = f.distance({x, y});
        worst = std::max(worst, std::fabs(want - got));
        EXPECT_EQ(f.isObstacle({x, y}), obstacles.count({x, y}) == 1);
      }
    }
  }
  // Propagating nearest-obstacle references over 8-neighbours is exact but
  // for rare sub-cell discrepancies; allow a hundredth of a cell.
  EXPECT_LT(worst, 0.01 * res) << "worst error " << worst << " m";
}

TEST(DistanceField, CopiesAreIndependentAndShareUntouchedTiles) {
  DistanceField a(DistanceField::Options{0.05, 0.5});
  a.addObstacle({0, 0});
  a.addObstacle({200, 0});
  a.update();
  DistanceField b = a;
  b.removeObstacle({0, 0});
  b.addObstacle({5, 0});
  b.update();
  EXPECT_NEAR(a.distance({3, 0}), 0.15, 1e-6);
  EXPECT_NEAR(b.distance({3, 0}), 0.10, 1e-6);
  EXPECT_NEAR(a.distance({-5, 0}), 0.25, 1e-6);
  EXPECT_NEAR(b.distance({-5, 0}), 0.5, 1e-6);  // capped: nothing within 10 cells
  // The far obstacle's tiles were not touched by b's update.
  EXPECT_TRUE(a.distances().sharesTileWith(b.distances(), TileGrid<float>::tileOf(200), 0));
}

TEST(DistanceField, InterpolationIsBilinearWithMatchingGradient) {
  const double res = 0.05;
  DistanceField f(DistanceField::Options{res, 1.0});
  for (int y = -30; y <= 30; ++y) f.addObstacle({0, y});  // a wall along x = 0.025
  f.addObstacle({15, 7});
  f.update();
  // At a cell centre: the distance between centres.
  EXPECT_NEAR(f.interpolate(0.025 + 5 * res, 0.025), 5 * res, 1e-6);
  // Between cell centres near the wall, linear in x.
  EXPECT_NEAR(f.interpolate(0.025 + 0.3 * res, 0.4), 0.3 * res, 1e-6);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  for (int k = 0; k < 200; ++k) {
    const double x = u(rng), y = u(rng);
    double gx, gy;
    f.interpolate(x, y, &gx, &gy);
    const double h = 1e-6;
    const double nx = (f.interpolate(x + h, y) - f.interpolate(x - h, y)) / (2 * h);
    const double ny = (f.interpolate(x, y + h) - f.interpolate(x, y - h)) / (2 * h);
    EXPECT_NEAR(gx, nx, 1e-3);
    EXPECT_NEAR(gy, ny, 1e-3);
  }
  // Far from everything: the cap, flat.
  double gx, gy;
  EXPECT_NEAR(f.interpolate(50.0, 50.0, &gx, &gy), 1.0, 1e-9);
  EXPECT_EQ(gx, 0.0);
  EXPECT_EQ(gy, 0.0);
}

TEST(LikelihoodFieldMap, InsertKeepsTheFieldInStepWithTheOccupancy) {
  LikelihoodFieldMap::Options o;
  o.occupancy.resolution = 0.05;
  o.max_distance = 0.5;
  LikelihoodFieldMap m(o);
  std::vector<Point2D> hits;
  for (int k = -20; k <= 20; ++k) hits.push_back({2.0, 0.05 * k});  // a wall 2 m ahead
  m.insert(oneGroup(hits), {0.0, 0.0, 0.0});
  EXPECT_NEAR(m.field().interpolate(2.0, 0.0), 0.0, 0.03);
  EXPECT_NEAR(m.field().interpolate(1.8, 0.0), 0.2, 0.03);
  // A copy, then the wall vanishes in the copy only (misses through it).
  LikelihoodFieldMap copy = m;
  std::vector<Point2D> through;
  for (int k = -20; k <= 20; ++k) through.push_back({3.0, 0.05 * k});
  for (int n = 0; n < 10; ++n) copy.insert(oneGroup(through), {0.0, 0.0, 0.0});
  EXPECT_NEAR(copy.field().interpolate(2.0, 0.0), 0.5, 0.03);
  EXPECT_NEAR(copy.field().interpolate(3.0, 0.0), 0.0, 0.03);
  EXPECT_NEAR(m.field().interpolate(2.0, 0.0), 0.0, 0.03);
}

// ---------------------------------------------------------------- ScanMatcher

namespace {
// A room whose walls run along cell centres (so the field is exact on them):
// x in [-3.975, 3.975], y in [-2.975, 2.975], plus a pillar and an alcove.
struct SyntheticRoom {
  std::vector<std::pair<Point2D, Point2D>> walls;
  DistanceField field{DistanceField::Options{0.05, 1.0}};

  SyntheticRoom() {
    const double a = 3.975, b = 2.975;
    walls = {{{-a, -b}, {a, -b}}, {{a, -b}, {a, b}}, {{a, b}, {-a, b}}, {{-a, b}, {-a, -b}},
             {{1.025, 0.525}, {1.525, 0.525}}, {{1.525, 0.525}, {1.525, 1.025}},
             {{1.525, 1.025}, {1.025, 1.025}}, {{1.025, 1.025}, {1.025, 0.525}},
             {{-2.025, -2.975}, {-2.025, -1.975}}};
    for (const auto& w : walls) {
      const double len = std::hypot(w.second.x - w.first.x, w.second.y - w.first.y);
      const int n = static_cast<int>(std::round(len / 0.05));
      for (int k = 0; k <= n; ++k) {
        const double t = n > 0 ? double(k) / n : 0.0;
        const double x = w.first.x + t * (w.second.x - w.first.x), y = w.first.y + t * (w.second.y - w.first.y);
        field.addObstacle({int(std::floor(x / 0.05)), int(std::floor(y / 0.05))});
      }
    }
    field.update();
  }

  // Ray-casts a 360-beam scan from `pose` (sensor at base_link); returns the hits in base_link.
  std::vector<Point2D> scan(const Pose2D& pose, int beams = 360) const {
    std::vector<Point2D> out;
    for (int i = 0; i < beams; ++i) {
      const double a = pose.theta + 2.0 * M_PI * i / beams;
      const double dx = std::cos(a), dy = std::sin(a);
      double best = 1e9;
      for (const auto& w : walls) {
        // Ray-segment intersection.
        const double ex = w.second.x - w.first.x, ey = w.second.y - w.first.y;
        const double den = dx * ey - dy * ex;
        if (std::fabs(den) < 1e-12) continue;
        const double qx = w.first.x - pose.x, qy = w.first.y - pose.y;
        const double t = (qx * ey - qy * ex) / den, s = (qx * dy - qy * dx) / den;
        if (t > 0 && s >= 0 && s <= 1) best = std::min(best, t);
      }
      if (best > 20) continue;
      const double wx = pose.x + best * dx, wy = pose.y + best * dy;
      out.push_back({std::cos(pose.theta) * (wx - pose.x) + std::sin(pose.theta) * (wy - pose.y),
                     -std::sin(pose.theta) * (wx - pose.x) + std::cos(pose.theta) * (wy - pose.y)});
    }
    return out;
  }
};
}  // namespace

TEST(ScanMatcher, RecoversAKnownOffset) {
  const SyntheticRoom room;
  const ScanMatcher matcher;
  const Pose2D truth(-0.4, 0.3, 0.2);
  const std::vector<Point2D> points = room.scan(truth);
  ASSERT_GT(points.size(), 300u);
  const Pose2D starts[] = {{-0.3, 0.25, 0.25}, {-0.5, 0.38, 0.15}, {-0.35, 0.2, 0.2}, {-0.48, 0.3, 0.27}};
  for (const Pose2D& start : starts) {
    const ScanMatcher::Result r = matcher.match(room.field, points, start);
    EXPECT_TRUE(r.converged);
    EXPECT_NEAR(r.pose.x, truth.x, 0.003);
    EXPECT_NEAR(r.pose.y, truth.y, 0.003);
    EXPECT_NEAR(r.pose.theta, truth.theta, 0.1 * M_PI / 180.0);
    EXPECT_GT(r.inlier_fraction, 0.95);
    EXPECT_GT(r.min_translation_information, 10.0);
    EXPECT_GT(r.covariance(0, 0), 0.0);
    EXPECT_LT(std::sqrt(r.covariance(0, 0)), 0.01);
  }
  // evaluate() agrees that the truth is a good fit and the start is not.
  EXPECT_GT(matcher.evaluate(room.field, points, truth).inlier_fraction, 0.95);
  EXPECT_LT(matcher.evaluate(room.field, points, truth).cost, matcher.evaluate(room.field, points, starts[0]).cost);
}

TEST(ScanMatcher, CauchySumsAreTheScalarFormulaToTheLastBit) {
  // The packed Cauchy loop (two points at a time) must give what the plain
  // per-point formula gives through DistanceField::interpolate, bit for bit
  // (matching stays deterministic across the two code paths), including
  // points off the map (an absent tile) and on tile borders, in either lane,
  // and an odd last point.
  const SyntheticRoom room;
  const std::vector<Point2D> scan = room.scan({0.3, -0.2, 0.1});
  const Point2D off_map{30.0, -40.0};  // no tile there
  const Point2D border{1.575, 0.8};    // x on a tile border (cell 31 of tile 0)
  std::vector<std::vector<Point2D>> sets;
  sets.push_back(scan);
  sets.back().push_back(off_map);
  sets.back().push_back(border);
  sets.push_back(sets.back());
  sets.back().pop_back();  // odd: the off-map point last and alone
  sets.push_back({off_map});
  sets.back().insert(sets.back().end(), scan.begin(), scan.end());
  sets.back().push_back(off_map);
  sets.back().push_back(off_map);  // both lanes off the map
  ASSERT_EQ(sets[0].size() % 2, 0u);
  ASSERT_EQ(sets[1].size() % 2, 1u);
  const Pose2D pose(0.31, -0.18, 0.11);
  ScanMatcher::Options o;
  o.loss.kind = RobustLoss::Kind::kCauchy;
  o.loss.scale = 0.05;
  for (const std::vector<Point2D>& points : sets) {
    const ScanMatcher::Result r = ScanMatcher(o).evaluate(room.field, points, pose);
    const double c = std::cos(pose.theta), s = std::sin(pose.theta), k2 = 0.05 * 0.05;
    double h00 = 0, h01 = 0, h02 = 0, h11 = 0, h12 = 0, h22 = 0, product = 1.0, inliers = 0;
    for (const Point2D& p : points) {
      const double rx = c * p.x - s * p.y, ry = s * p.x + c * p.y;
      double gx, gy;
      const double d = room.field.interpolate(pose.x + rx, pose.y + ry, &gx, &gy);
      const double jt = gy * rx - gx * ry;
      const double q = k2 + d * d, w = k2 / q;
      product *= q * (1.0 / k2);
      inliers += d < o.inlier_distance ? 1.0 : 0.0;
      const double wgx = w * gx, wgy = w * gy, wjt = w * jt;
      h00 += wgx * gx;
      h01 += wgx * gy;
      h02 += wgx * jt;
      h11 += wgy * gy;
      h12 += wgy * jt;
      h22 += wjt * jt;
    }
    SCOPED_TRACE(points.size());
    EXPECT_EQ(r.information(0, 0), h00);
    EXPECT_EQ(r.information(0, 1), h01);
    EXPECT_EQ(r.information(0, 2), h02);
    EXPECT_EQ(r.information(1, 1), h11);
    EXPECT_EQ(r.information(1, 2), h12);
    EXPECT_EQ(r.information(2, 2), h22);
    EXPECT_EQ(r.cost, k2 * std::log(product));
    EXPECT_EQ(r.inlier_fraction, inliers / static_cast<double>(points.size()));
    EXPECT_GT(h00, 0.0);
  }
}

TEST(ScanMatcher, RobustLossIgnoresOutliers) {
  const SyntheticRoom room;
  const Pose2D truth(0.5, -0.6, -0.4);
  std::vector<Point2D> points = room.scan(truth);
  const std::size_t good = points.size();
  // A third more points from things not in the map (people, clutter), all
  // 0.5 - 1.5 m off the walls, on one side.
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> ux(-1.0, 2.0), uy(1.5, 2.5);
  while (points.size() < good * 4 / 3) {
    const double wx = ux(rng), wy = uy(rng);
    const double c = std::cos(truth.theta), s = std::sin(truth.theta);
    points.push_back({c * (wx - truth.x) + s * (wy - truth.y), -s * (wx - truth.x) + c * (wy - truth.y)});
  }
  const Pose2D start(0.56, -0.55, -0.37);
  ScanMatcher::Options o;
  o.loss = {RobustLoss::Kind::kCauchy, 0.03};
  const ScanMatcher::Result robust = ScanMatcher(o).match(room.field, points, start);
  EXPECT_NEAR(robust.pose.x, truth.x, 0.005);
  EXPECT_NEAR(robust.pose.y, truth.y, 0.005);
  EXPECT_NEAR(robust.pose.theta, truth.theta, 0.2 * M_PI / 180.0);
  EXPECT_LT(robust.inlier_fraction, 0.8);  // it knows a quarter of the points do not fit
  o.loss = {RobustLoss::Kind::kTukey, 0.1};
  const ScanMatcher::Result tukey = ScanMatcher(o).match(room.field, points, start);
  EXPECT_NEAR(tukey.pose.x, truth.x, 0.005);
  EXPECT_NEAR(tukey.pose.y, truth.y, 0.005);
  // Plain least squares is dragged off by them.
  o.loss = {RobustLoss::Kind::kSquared, 1.0};
  const ScanMatcher::Result plain = ScanMatcher(o).match(room.field, points, start);
  EXPECT_GT(std::hypot(plain.pose.x - truth.x, plain.pose.y - truth.y), 0.02);
}

TEST(ScanMatcher, FlagsADegenerateCorridor) {
  // Two parallel walls only: sliding along them costs nothing.
  DistanceField f(DistanceField::Options{0.05, 1.0});
  for (int x = -200; x <= 200; ++x) {
    f.addObstacle({x, -20});
    f.addObstacle({x, 20});
  }
  f.update();
  std::vector<Point2D> points;
  for (int k = -40; k <= 40; ++k) {
    points.push_back({0.05 * k + 0.025, -0.975});
    points.push_back({0.05 * k + 0.025, 1.025});
  }
  const ScanMatcher matcher;
  const ScanMatcher::Result r = matcher.match(f, points, {0.0, 0.02, 0.0});
  EXPECT_NEAR(r.pose.y, 0.0, 0.003);
  EXPECT_LT(r.min_translation_information, 1e-6);
  // A prior holds it where the prediction was along the corridor.
  ScanMatcher::Prior prior;
  prior.pose = {0.3, 0.02, 0.0};
  prior.information.diagonal() << 1.0, 1.0, 1.0;  // weak next to 162 points
  const ScanMatcher::Result p = matcher.match(f, points, {0.3, 0.02, 0.0}, &prior);
  EXPECT_NEAR(p.pose.x, 0.3, 1e-3);
  EXPECT_NEAR(p.pose.y, 0.0, 0.003);
}

TEST(ScanMatcher, CollectsThinnedPoints) {
  PointCloud c;
  PointCloud::Group g;
  for (int k = 0; k < 100; ++k) g.hits.push_back({1.0, 0.01 * k});
  c.groups = {g, g};
  std::vector<Point2D> out;
  ScanMatcher::collectPoints(c, 0.0, 0, out);
  EXPECT_EQ(out.size(), 200u);
  ScanMatcher::collectPoints(c, 0.045, 0, out);  // every fifth point
  EXPECT_EQ(out.size(), 40u);
  ScanMatcher::collectPoints(c, 0.0, 50, out);
  EXPECT_EQ(out.size(), 50u);
}
