// Frontier exploration of the small room in lockstep (simulator, SLAM,
// costmap, explorer, navigator): it maps the reachable free area, finishes
// because no frontier is left, and does not touch a wall.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "wheelchair_nav/exploration_run.h"
#include "wheelchair_nav/reachable_area.h"

namespace wheelchair_nav {
namespace {

TEST(ExplorationRun, ExploresTheSmallRoomToCompletion) {
  ExplorationRun::Options o;
  o.world = "small_room";
  o.slam.plugin = "likelihood_field";
  o.time_limit_s = 900.0;
  const ExplorationRun::Result r = ExplorationRun(o).run();
  EXPECT_GT(r.reachable_cells, 10000u);
  EXPECT_GE(r.coverage, 0.95) << "finished: " << r.finish << " after " << r.sim_s << " s";
  EXPECT_EQ(r.finish, "no frontier left");
  EXPECT_LT(r.sim_s, 900.0);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.goals_reached, 0);
  ASSERT_FALSE(r.coverage_curve.empty());
  // The curve only rises (within a cell or two of SLAM's map changes).
  EXPECT_GE(r.coverage_curve.back().share + 0.01, r.coverage_curve.front().share);
  RecordProperty("coverage", std::to_string(r.coverage));
  RecordProperty("sim_s", std::to_string(r.sim_s));
  RecordProperty("wall_s", std::to_string(r.wall_s));
}

TEST(ExplorationRun, StuckSecondsCountsLongSpellsInOnePlace) {
  std::vector<wheelchair_hw::StampedPose> path;
  double t = 0.0;
  auto drive = [&](double x0, double x1, double seconds) {  // at 10 Hz
    for (int k = 0; k < static_cast<int>(seconds * 10.0); ++k, t += 0.1) {
      path.push_back({t, {x0 + (x1 - x0) * k / (seconds * 10.0), 0.0, 0.0}});
    }
  };
  drive(0.0, 10.0, 25.0);   // 0.4 m/s
  drive(10.0, 10.3, 90.0);  // dithering on 0.3 m for 90 s
  drive(10.3, 20.0, 25.0);
  drive(20.0, 20.2, 40.0);  // a stop shorter than a minute
  drive(20.2, 30.0, 25.0);
  // The 90 s, and the seconds on the way in and out within 0.5 m of them (1.25 s each at 0.4 m/s).
  const double stuck = ExplorationRun::stuckSeconds(path);
  EXPECT_GE(stuck, 90.0);
  EXPECT_LE(stuck, 92.6);
  // Spells of 30 s count the 40 s stop too.
  const double stuck_30 = ExplorationRun::stuckSeconds(path, 0.5, 30.0);
  EXPECT_GE(stuck_30, 130.0);
  EXPECT_LE(stuck_30, 135.2);
  EXPECT_EQ(ExplorationRun::stuckSeconds(path, 0.1), 0.0);  // 0.3 m is more than that
  EXPECT_EQ(ExplorationRun::stuckSeconds({}), 0.0);
}

TEST(ExplorationRun, CoverageCountsTheMappedShareOfTheReachableArea) {
  wheelchair_hw::OccupancyGrid world(20, 10, 0.1, 0.0, 0.0, wheelchair_hw::OccupancyGrid::kFree);
  for (int y = 0; y < 10; ++y) world.set(10, y, wheelchair_hw::OccupancyGrid::kOccupied);  // two halves
  const wheelchair_hw::Pose2D start{0.5, 0.5, 0.0};
  const ReachableArea::Result reach = ReachableArea(ReachableArea::Options()).compute(world, start);
  EXPECT_EQ(reach.area_cells, 100u);  // the left half only
  // A SLAM map starting at the start pose that knows the left 5 columns.
  wheelchair_hw::OccupancyGrid map(20, 10, 0.1, -0.5, -0.5, wheelchair_hw::OccupancyGrid::kUnknown);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 5; ++x) map.set(x, y, wheelchair_hw::OccupancyGrid::kFree);
  }
  EXPECT_NEAR(ExplorationRun::coverage(world, reach.area, reach.area_cells, map, start), 0.5, 1e-9);
  // Cell by cell: the left half's first 5 columns mapped, its next 5 missed, the right half unreachable.
  const std::vector<uint8_t> cells = ExplorationRun::coverageCells(world, reach.area, map, start);
  ASSERT_EQ(cells.size(), world.cells().size());
  EXPECT_EQ(cells[world.index(2, 3)], ExplorationRun::kMapped);
  EXPECT_EQ(cells[world.index(7, 3)], ExplorationRun::kMissed);
  EXPECT_EQ(cells[world.index(15, 3)], ExplorationRun::kUnreachable);
  // No map yet: every reachable cell is missed.
  const std::vector<uint8_t> none = ExplorationRun::coverageCells(world, reach.area, wheelchair_hw::OccupancyGrid(), start);
  EXPECT_EQ(static_cast<std::size_t>(std::count(none.begin(), none.end(), ExplorationRun::kMissed)), 100u);
}

// A 4 x 2 m room with walls all round, split by a wall with a gap of `gap` cells (0.1 m each)
// at y in [8, 8 + gap).
wheelchair_hw::OccupancyGrid splitRoom(int gap) {
  using wheelchair_hw::OccupancyGrid;
  OccupancyGrid world(40, 20, 0.1, 0.0, 0.0, OccupancyGrid::kFree);
  for (int x = 0; x < 40; ++x) {
    world.set(x, 0, OccupancyGrid::kOccupied);
    world.set(x, 19, OccupancyGrid::kOccupied);
  }
  for (int y = 0; y < 20; ++y) {
    world.set(0, y, OccupancyGrid::kOccupied);
    world.set(39, y, OccupancyGrid::kOccupied);
    if (y < 8 || y >= 8 + gap) world.set(20, y, OccupancyGrid::kOccupied);
  }
  return world;
}

ReachableArea::Options box(double length, double width) {
  ReachableArea::Options o;
  o.footprint = wheelchair_hw::Polygon({{-length / 2, -width / 2}, {length / 2, -width / 2}, {length / 2, width / 2},
                                        {-length / 2, width / 2}});
  return o;
}

TEST(ReachableArea, IsWhereTheFootprintFits) {
  const wheelchair_hw::OccupancyGrid world = splitRoom(4);
  const wheelchair_hw::Pose2D start{1.0, 1.0, 0.0};
  const ReachableArea::Result any = ReachableArea(ReachableArea::Options()).compute(world, start);
  EXPECT_TRUE(any.area[world.index(30, 10)]);  // a point passes the 0.4 m gap
  EXPECT_TRUE(any.area[world.index(1, 1)]);
  EXPECT_EQ(any.area_cells, 38u * 18u - 14u);  // every free cell but the dividing wall's
  // A 1 m square does not pass, and cannot reach into the corners.
  const ReachableArea::Result square = ReachableArea(box(1.0, 1.0)).compute(world, start);
  EXPECT_FALSE(square.area[world.index(30, 10)]);
  EXPECT_TRUE(square.area[world.index(10, 10)]);
  EXPECT_TRUE(square.area[world.index(1, 10)]);   // within 0.5 m of a position by the wall
  EXPECT_FALSE(square.area[world.index(1, 1)]);   // a corner the inscribed disc cannot sweep
  EXPECT_FALSE(square.area[world.index(0, 10)]);  // walls are never counted
  EXPECT_FALSE(square.positions[world.index(3, 10)]);  // its centre keeps 0.5 m (and half a cell) off
  EXPECT_TRUE(square.positions[world.index(6, 10)]);
}

TEST(ReachableArea, ALongChairPassesANarrowGapOnlyLengthways) {
  // A 1.2 x 0.3 m chair and a 0.5 m gap in a 1.8 m tall room: it fits through facing
  // along x, and it can turn to face that way in the open room, so it passes; a 0.6 m
  // wide one cannot.
  const wheelchair_hw::OccupancyGrid world = splitRoom(5);
  const wheelchair_hw::Pose2D start{1.0, 1.0, M_PI / 2};
  EXPECT_TRUE(ReachableArea(box(1.2, 0.3)).compute(world, start).positions[world.index(30, 10)]);
  EXPECT_FALSE(ReachableArea(box(1.2, 0.6)).compute(world, start).positions[world.index(30, 10)]);
  // Unknown cells block like walls.
  wheelchair_hw::OccupancyGrid unknown_gap = world;
  for (int y = 8; y < 13; ++y) unknown_gap.set(20, y, wheelchair_hw::OccupancyGrid::kUnknown);
  EXPECT_FALSE(ReachableArea(ReachableArea::Options()).compute(unknown_gap, start).area[world.index(30, 10)]);
  // A start where the footprint fits in no heading reaches nothing.
  EXPECT_EQ(ReachableArea(box(1.2, 0.6)).compute(world, {0.15, 0.15, 0.0}).position_cells, 0u);
}

}  // namespace
}  // namespace wheelchair_nav
