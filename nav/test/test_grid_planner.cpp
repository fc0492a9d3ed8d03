#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "wheelchair_nav/costmap.h"
#include "wheelchair_nav/grid_planner.h"

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;
using wheelchair_nav::Costmap;
using wheelchair_nav::GridPlanner;

namespace {

OccupancyGrid freeGrid(int w, int h) { return OccupancyGrid(w, h, 0.05, 0.0, 0.0, OccupancyGrid::kFree); }

void fillRect(OccupancyGrid& g, int x0, int y0, int x1, int y1, int8_t value) {
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) g.set(x, y, value);
  }
}

GridPlanner planner(GridPlanner::Algorithm algorithm, bool smooth = true) {
  GridPlanner::Options o;
  o.algorithm = algorithm;
  o.smooth = smooth;
  return GridPlanner(o);
}

// 6 x 6 m of floor with a closed room (3 to 5 m on both axes) in it.
OccupancyGrid closedRoom() {
  OccupancyGrid g = freeGrid(120, 120);
  fillRect(g, 60, 60, 100, 61, OccupancyGrid::kOccupied);
  fillRect(g, 60, 99, 100, 100, OccupancyGrid::kOccupied);
  fillRect(g, 60, 60, 61, 100, OccupancyGrid::kOccupied);
  fillRect(g, 99, 60, 100, 100, OccupancyGrid::kOccupied);
  return g;
}

// Every pose of the path keeps the chair's centre out of inscribed cells.
void expectClear(const Costmap& cm, const GridPlanner::Result& r) {
  for (const Pose2D& p : r.path) ASSERT_LT(cm.costAt(p.x, p.y), Costmap::kInscribed) << p.x << " " << p.y;
}

}  // namespace

TEST(GridPlanner, OpenGridGivesNearlyTheStraightLine) {
  const Costmap cm(freeGrid(200, 200));
  const Pose2D start(1.0, 1.0, 0.0), goal(9.0, 6.0, 0.5);
  for (auto algorithm : {GridPlanner::Algorithm::kAStar, GridPlanner::Algorithm::kDijkstra}) {
    const GridPlanner::Result r = planner(algorithm).plan(cm, start, goal);
    ASSERT_TRUE(r.ok) << r.reason;
    const double straight = std::hypot(8.0, 5.0);
    EXPECT_GE(r.length_m, straight - 1e-9);
    EXPECT_LT(r.length_m, straight * 1.02);
    EXPECT_GT(r.expanded, 0);
    ASSERT_GE(r.path.size(), 3u);
    EXPECT_DOUBLE_EQ(r.path.front().x, 1.0);
    EXPECT_DOUBLE_EQ(r.path.front().y, 1.0);
    EXPECT_DOUBLE_EQ(r.path.back().x, 9.0);
    EXPECT_DOUBLE_EQ(r.path.back().y, 6.0);
    EXPECT_DOUBLE_EQ(r.path.back().theta, 0.5);
    const Pose2D& mid = r.path[r.path.size() / 2];
    EXPECT_NEAR(mid.theta, std::atan2(5.0, 8.0), 0.1);
    // Dense: about one pose per cell.
    for (std::size_t k = 1; k < r.path.size(); ++k) {
      EXPECT_LE(std::hypot(r.path[k].x - r.path[k - 1].x, r.path[k].y - r.path[k - 1].y), 0.05 * 1.0001);
    }
  }
}

TEST(GridPlanner, UnsmoothedPathIsEightConnected) {
  const Costmap cm(freeGrid(100, 100));
  const GridPlanner::Result r = planner(GridPlanner::Algorithm::kAStar, false).plan(cm, {0.5, 0.5, 0.0}, {4.0, 2.0, 0.0});
  ASSERT_TRUE(r.ok) << r.reason;
  // Cell centre to cell centre; the ends are the start and goal themselves.
  for (std::size_t k = 2; k + 1 < r.path.size(); ++k) {
    EXPECT_LE(std::hypot(r.path[k].x - r.path[k - 1].x, r.path[k].y - r.path[k - 1].y), 0.05 * std::sqrt(2.0) + 1e-9);
  }
  // The octile distance from cell (10, 10) to (80, 40): 30 diagonal and 40 straight steps.
  EXPECT_NEAR(r.cost, 0.05 * (30 * std::sqrt(2.0) + 40), 1e-9);
}

TEST(GridPlanner, DetoursAroundAWall) {
  OccupancyGrid g = freeGrid(200, 200);
  fillRect(g, 100, 0, 101, 159, OccupancyGrid::kOccupied);  // x = 5 m, up to y = 8 m
  const Costmap cm(g);
  const GridPlanner::Result r = planner(GridPlanner::Algorithm::kAStar).plan(cm, {3.0, 2.0, 0.0}, {7.0, 2.0, 0.0});
  ASSERT_TRUE(r.ok) << r.reason;
  double max_y = 0.0;
  for (const Pose2D& p : r.path) max_y = std::max(max_y, p.y);
  EXPECT_GT(max_y, 8.0 + cm.inscribedRadius());
  EXPECT_GT(r.length_m, 2 * (8.0 + 0.325 - 2.0) + 0.5);
  EXPECT_LT(r.length_m, 2 * std::hypot(2.0, 6.5) * 1.15);
  expectClear(cm, r);
}

TEST(GridPlanner, StartOrGoalInAnObstacle) {
  OccupancyGrid g = freeGrid(100, 100);
  fillRect(g, 50, 0, 51, 99, OccupancyGrid::kOccupied);
  const Costmap cm(g);
  const GridPlanner p;
  GridPlanner::Result r = p.plan(cm, {2.525, 2.5, 0.0}, {4.0, 2.0, 0.0});
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, "start is in an obstacle");
  r = p.plan(cm, {2.4, 2.5, 0.0}, {4.0, 2.0, 0.0});  // inscribed, not lethal
  EXPECT_EQ(r.reason, "start is in an obstacle");
  r = p.plan(cm, {1.0, 2.0, 0.0}, {2.55, 2.5, 0.0});
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, "goal is in an obstacle");
  EXPECT_TRUE(r.path.empty());
}

TEST(GridPlanner, BadPosesGiveReasons) {
  const Costmap cm(freeGrid(100, 100));
  const GridPlanner p;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(p.plan(cm, {1.0, 1.0, 0.0}, {7.0, 2.0, 0.0}).reason, "goal is outside the map");
  EXPECT_EQ(p.plan(cm, {-1.0, 1.0, 0.0}, {2.0, 2.0, 0.0}).reason, "start is outside the map");
  EXPECT_EQ(p.plan(cm, {1.0, 1.0, 0.0}, {nan, 2.0, 0.0}).reason, "goal pose is not finite");
  EXPECT_EQ(p.plan(cm, {1.0, 1.0, nan}, {2.0, 2.0, 0.0}).reason, "start pose is not finite");
  EXPECT_EQ(p.plan(cm, {1.0, 1.0, 0.0}, {1e300, 2.0, 0.0}).reason, "goal is outside the map");
}

TEST(GridPlanner, SameCellGivesStartAndGoal) {
  const Costmap cm(freeGrid(100, 100));
  const GridPlanner::Result r = GridPlanner().plan(cm, {2.51, 2.51, 0.1}, {2.52, 2.52, 1.0});
  ASSERT_TRUE(r.ok) << r.reason;
  ASSERT_EQ(r.path.size(), 2u);
  EXPECT_NEAR(r.path.front().theta, M_PI / 4, 1e-9);
  EXPECT_DOUBLE_EQ(r.path.back().theta, 1.0);
}

TEST(GridPlanner, UnreachableGoalInAClosedRoom) {
  const Costmap cm(closedRoom());
  for (auto algorithm : {GridPlanner::Algorithm::kAStar, GridPlanner::Algorithm::kDijkstra}) {
    const GridPlanner::Result r = planner(algorithm).plan(cm, {1.0, 1.0, 0.0}, {4.0, 4.0, 0.0});
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.reason, "no path: goal unreachable");
    EXPECT_GT(r.expanded, 1000);
  }
  // From inside it is the way out that is missing.
  EXPECT_EQ(GridPlanner().plan(cm, {4.0, 4.0, 0.0}, {1.0, 1.0, 0.0}).reason, "no path: goal unreachable");
}

TEST(GridPlanner, DijkstraAndAStarFindEqualCostsAndAStarExpandsLess) {
  OccupancyGrid g = freeGrid(200, 160);
  fillRect(g, 40, 20, 45, 130, OccupancyGrid::kOccupied);
  fillRect(g, 90, 30, 95, 159, OccupancyGrid::kOccupied);
  fillRect(g, 130, 0, 135, 110, OccupancyGrid::kOccupied);
  fillRect(g, 150, 120, 170, 125, OccupancyGrid::kOccupied);
  const Costmap cm(g);
  const Pose2D start(0.6, 4.0, 0.0), goal(9.2, 7.0, 0.0);
  const auto a = planner(GridPlanner::Algorithm::kAStar, false).plan(cm, start, goal);
  const auto d = planner(GridPlanner::Algorithm::kDijkstra, false).plan(cm, start, goal);
  ASSERT_TRUE(a.ok) << a.reason;
  ASSERT_TRUE(d.ok) << d.reason;
  EXPECT_NEAR(a.cost, d.cost, 1e-9 * d.cost);
  EXPECT_LT(a.expanded, d.expanded);
  expectClear(cm, a);
  expectClear(cm, d);
  // Smoothing never makes a path longer.
  const auto smooth = planner(GridPlanner::Algorithm::kAStar, true).plan(cm, start, goal);
  ASSERT_TRUE(smooth.ok);
  EXPECT_LE(smooth.length_m, a.length_m + 1e-9);
  expectClear(cm, smooth);
}

TEST(GridPlanner, CostWeightKeepsTheChairAwayFromWalls) {
  // A 2 m wide corridor with the goal round a corner: the shortest path hugs the inner corner.
  OccupancyGrid g(160, 160, 0.05, 0.0, 0.0, OccupancyGrid::kOccupied);
  fillRect(g, 20, 20, 59, 139, OccupancyGrid::kFree);
  fillRect(g, 20, 100, 139, 139, OccupancyGrid::kFree);
  const Costmap cm(g);
  GridPlanner::Options shortest;
  shortest.cost_weight = 0.0;
  const Pose2D start(2.0, 1.5, M_PI / 2), goal(6.5, 6.0, 0.0);
  const auto near = GridPlanner(shortest).plan(cm, start, goal);
  const auto careful = GridPlanner().plan(cm, start, goal);
  ASSERT_TRUE(near.ok && careful.ok);
  auto worst = [&](const GridPlanner::Result& r) {
    int c = 0;
    for (const Pose2D& p : r.path) c = std::max<int>(c, cm.costAt(p.x, p.y));
    return c;
  };
  EXPECT_LT(near.length_m, careful.length_m);
  EXPECT_GT(worst(near), worst(careful));
}

TEST(GridPlanner, UnknownSpaceOnlyWhenAllowed) {
  OccupancyGrid g = freeGrid(100, 100);
  fillRect(g, 60, 0, 99, 99, OccupancyGrid::kUnknown);
  const Costmap cm(g);
  const Pose2D start(1.0, 1.0, 0.0), goal(4.0, 4.0, 0.0);
  EXPECT_EQ(GridPlanner().plan(cm, start, goal).reason, "goal is in unknown space (allow_unknown is off)");
  GridPlanner::Options o;
  o.allow_unknown = true;
  const auto r = GridPlanner(o).plan(cm, start, goal);
  EXPECT_TRUE(r.ok) << r.reason;
}

TEST(GridPlanner, BadOptionsAreNamed) {
  auto error = [](auto change) {
    GridPlanner::Options o;
    change(o);
    try {
      GridPlanner p(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("<no exception>");
  };
  EXPECT_NE(error([](GridPlanner::Options& o) { o.lethal_cost = 0; }).find("lethal_cost"), std::string::npos);
  EXPECT_NE(error([](GridPlanner::Options& o) { o.lethal_cost = 255; }).find("lethal_cost"), std::string::npos);
  EXPECT_NE(error([](GridPlanner::Options& o) { o.cost_weight = -1.0; }).find("cost_weight"), std::string::npos);
  EXPECT_NE(error([](GridPlanner::Options& o) { o.unknown_cost = 300; }).find("unknown_cost"), std::string::npos);
}

TEST(GridPlanner, CostsFromTheStartReachEveryOpenCellAndNoneInAClosedRoom) {
  const Costmap cm(closedRoom());
  GridPlanner::Options o;
  o.algorithm = GridPlanner::Algorithm::kDijkstra;
  o.cost_weight = 0.0;
  const GridPlanner lengths(o);
  const std::vector<double> d = lengths.costsFrom(cm, {1.0, 1.0});
  ASSERT_EQ(d.size(), cm.costs().size());
  int sx, sy, cx, cy;
  ASSERT_TRUE(cm.worldToCell(1.0, 1.0, sx, sy));
  EXPECT_EQ(d[cm.index(sx, sy)], 0.0);
  // Along a row and a diagonal of open cells: 0.05 m and 0.05 * sqrt(2) m a step.
  EXPECT_NEAR(d[cm.index(sx + 40, sy)], 40 * 0.05, 1e-9);
  EXPECT_NEAR(d[cm.index(sx + 30, sy + 30)], 30 * 0.05 * std::sqrt(2.0), 1e-9);
  // Inside the closed room: nothing; its walls neither.
  ASSERT_TRUE(cm.worldToCell(4.0, 4.0, cx, cy));
  EXPECT_TRUE(std::isinf(d[cm.index(cx, cy)]));
  EXPECT_TRUE(std::isinf(d[cm.index(60, 80)]));
  // The same length as a plan's cost with the same options.
  const GridPlanner::Result r = lengths.plan(cm, {1.0, 1.0, 0.0}, {5.5, 1.0, 0.0});
  ASSERT_TRUE(r.ok) << r.reason;
  ASSERT_TRUE(cm.worldToCell(5.5, 1.0, cx, cy));
  EXPECT_NEAR(d[cm.index(cx, cy)], r.cost, 1e-9);
  // Off the map or not finite: empty.
  EXPECT_TRUE(lengths.costsFrom(cm, {-1.0, 1.0}).empty());
  EXPECT_TRUE(lengths.costsFrom(cm, {std::nan(""), 1.0}).empty());
}
