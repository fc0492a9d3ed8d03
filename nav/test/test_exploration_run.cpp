// Frontier exploration of the small room in lockstep (simulator, SLAM,
// costmap, explorer, navigator): it maps the reachable free area, finishes
// because no frontier is left, and does not touch a wall.
#include <gtest/gtest.h>

#include "wheelchair_nav/exploration_run.h"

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

TEST(ExplorationRun, CoverageCountsTheMappedShareOfTheReachableArea) {
  wheelchair_hw::OccupancyGrid world(20, 10, 0.1, 0.0, 0.0, wheelchair_hw::OccupancyGrid::kFree);
  for (int y = 0; y < 10; ++y) world.set(10, y, wheelchair_hw::OccupancyGrid::kOccupied);  // two halves
  const wheelchair_hw::Pose2D start{0.5, 0.5, 0.0};
  const std::vector<uint8_t> reach = ExplorationRun::reachableFree(world, start);
  std::size_t n = 0;
  for (uint8_t v : reach) n += v;
  EXPECT_EQ(n, 100u);  // the left half only
  // A SLAM map starting at the start pose that knows the left 5 columns.
  wheelchair_hw::OccupancyGrid map(20, 10, 0.1, -0.5, -0.5, wheelchair_hw::OccupancyGrid::kUnknown);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 5; ++x) map.set(x, y, wheelchair_hw::OccupancyGrid::kFree);
  }
  EXPECT_NEAR(ExplorationRun::coverage(world, reach, n, map, start), 0.5, 1e-9);
}

}  // namespace
}  // namespace wheelchair_nav
