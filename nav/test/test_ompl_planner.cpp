// The OMPL global planner on hand-made grids: open space, a wall with a door
// the chair fits through, a closed wall, goals in obstacles or off the map,
// every algorithm and state space; every returned pose is collision-free.
#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/DubinsStateSpace.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "dubins_space.h"
#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_nav/ompl_planner.h"

namespace wheelchair_nav {
namespace {

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;

// A 12 x 8 m room (0.05 m cells) with walls all round; optionally a wall at
// x = 6 with a door of `door` metres (0: no door) centred at y = 4.
OccupancyGrid room(bool inner_wall, double door) {
  OccupancyGrid g(240, 160, 0.05, 0.0, 0.0, OccupancyGrid::kFree);
  for (int x = 0; x < 240; ++x) {
    for (int y = 0; y < 160; ++y) {
      const bool border = x < 2 || y < 2 || x >= 238 || y >= 158;
      const bool wall = inner_wall && x >= 119 && x <= 121 && std::fabs((y + 0.5) * 0.05 - 4.0) >= 0.5 * door;
      if (border || wall) g.set(x, y, OccupancyGrid::kOccupied);
    }
  }
  return g;
}

void expectValidPath(const Costmap& costmap, const OmplPlanner::Result& r, const Pose2D& start, const Pose2D& goal) {
  ASSERT_TRUE(r.ok) << r.reason;
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_NEAR(r.path.front().x, start.x, 1e-6);
  EXPECT_NEAR(r.path.front().y, start.y, 1e-6);
  EXPECT_NEAR(r.path.back().x, goal.x, 1e-6);
  EXPECT_NEAR(r.path.back().y, goal.y, 1e-6);
  EXPECT_NEAR(wheelchair_hw::normalizeAngle(r.path.back().theta - goal.theta), 0.0, 1e-6);
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    EXPECT_FALSE(costmap.footprintInCollision(r.path[i]))
        << "pose " << i << " collides (drivable " << r.drivable << ", from the guide " << r.from_guide << ")";
    if (i > 0) {
      EXPECT_LT(std::hypot(r.path[i].x - r.path[i - 1].x, r.path[i].y - r.path[i - 1].y), 0.1) << "gap at " << i;
    }
  }
}

TEST(OmplPlanner, OpenRoomGivesANearlyStraightPath) {
  const Costmap costmap(room(false, 0.0));
  const Pose2D start{2.0, 4.0, 0.0}, goal{10.0, 4.0, 0.0};
  const OmplPlanner::Result r = OmplPlanner().plan(costmap, start, goal);
  expectValidPath(costmap, r, start, goal);
  EXPECT_LT(r.length_m, 8.0 * 1.1);
  EXPECT_LE(r.time_s, 0.5 + 0.05);
}

TEST(OmplPlanner, HeadingsBeyondPiArePlannedFor) {
  // Odometry and SLAM headings need not lie in [-pi, pi]; OMPL's SE(2) rejects those.
  const Costmap costmap(room(false, 0.0));
  for (double yaw : {2.0 * M_PI + 0.1, M_PI, -M_PI}) {
    const Pose2D start{2.0, 4.0, yaw}, goal{10.0, 4.0, -2.0 * M_PI};
    const OmplPlanner::Result r = OmplPlanner().plan(costmap, start, goal);
    ASSERT_TRUE(r.ok) << "start yaw " << yaw << ": " << r.reason;
    EXPECT_NEAR(r.path.back().x, goal.x, 1e-6);
    EXPECT_NEAR(wheelchair_hw::normalizeAngle(r.path.back().theta - goal.theta), 0.0, 1e-6);
  }
}

TEST(OmplPlanner, ThroughADoorTheChairFits) {
  const Costmap costmap(room(true, 1.2));
  const Pose2D start{2.0, 2.0, 0.0}, goal{10.0, 6.0, M_PI / 2};
  for (auto a : {OmplPlanner::Algorithm::kRrtStar, OmplPlanner::Algorithm::kInformedRrtStar,
                 OmplPlanner::Algorithm::kPrmStar}) {
    OmplPlanner::Options o;
    o.algorithm = a;
    const OmplPlanner::Result r = OmplPlanner(o).plan(costmap, start, goal);
    expectValidPath(costmap, r, start, goal);
    // It passes the door: some pose at the wall within the gap.
    bool through = false;
    for (const Pose2D& p : r.path) through = through || (std::fabs(p.x - 6.0) < 0.1 && std::fabs(p.y - 4.0) < 0.3);
    EXPECT_TRUE(through);
    EXPECT_GT(r.length_m, std::hypot(8.0, 4.0) - 1e-6);
    // As the chair drives it: every pose faces its move, or turns on the spot.
    EXPECT_TRUE(r.drivable);
    for (std::size_t i = 1; i < r.path.size(); ++i) {
      const Pose2D& a = r.path[i - 1];
      const Pose2D& b = r.path[i];
      if (std::hypot(b.x - a.x, b.y - a.y) < 1e-9) continue;
      EXPECT_NEAR(wheelchair_hw::normalizeAngle(std::atan2(b.y - a.y, b.x - a.x) - a.theta), 0.0, 1e-9) << "pose " << i - 1;
    }
  }
  // Off, the SE(2) path as OMPL gives it.
  OmplPlanner::Options o;
  o.drivable = false;
  const OmplPlanner::Result se2 = OmplPlanner(o).plan(costmap, start, goal);
  expectValidPath(costmap, se2, start, goal);
  EXPECT_FALSE(se2.drivable);
}

TEST(OmplPlanner, CurvatureLimitedSpaces) {
  const Costmap costmap(room(true, 1.4));
  const Pose2D start{2.0, 4.0, 0.0}, goal{10.0, 4.0, 0.0};
  for (auto s : {OmplPlanner::Space::kReedsShepp, OmplPlanner::Space::kDubins}) {
    OmplPlanner::Options o;
    o.space = s;
    o.time_limit_s = 1.0;
    const OmplPlanner::Result r = OmplPlanner(o).plan(costmap, start, goal);
    expectValidPath(costmap, r, start, goal);
  }
}

// The planner's own Dubins space against OMPL's (on states clear of the
// near-equal ones where OMPL's asserts): the same distances and midpoints.
TEST(OmplPlanner, DubinsSpaceAgreesWithOmplsOnGeneralStates) {
  namespace ob = ompl::base;
  const double r = 0.6;
  auto ours = std::make_shared<DubinsSpace>(r);
  auto theirs = std::make_shared<ob::DubinsStateSpace>(r);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(-5.0);
  bounds.setHigh(5.0);
  ours->setBounds(bounds);
  theirs->setBounds(bounds);
  ours->setup();
  theirs->setup();
  ours->sanityChecks();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-5.0, 5.0), yaw(-M_PI, M_PI);
  ob::ScopedState<ob::SE2StateSpace> a(ours), b(ours), mid_ours(ours);
  ob::ScopedState<ob::SE2StateSpace> a2(theirs), b2(theirs), mid_theirs(theirs);
  for (int i = 0; i < 5000; ++i) {
    a->setXY(xy(rng), xy(rng));
    a->setYaw(yaw(rng));
    b->setXY(xy(rng), xy(rng));
    b->setYaw(yaw(rng));
    if (std::hypot(a->getX() - b->getX(), a->getY() - b->getY()) < 0.1) continue;
    a2->setXY(a->getX(), a->getY());
    a2->setYaw(a->getYaw());
    b2->setXY(b->getX(), b->getY());
    b2->setYaw(b->getYaw());
    ASSERT_NEAR(ours->distance(a.get(), b.get()), theirs->distance(a2.get(), b2.get()), 1e-6) << i;
    ours->interpolate(a.get(), b.get(), 0.5, mid_ours.get());
    theirs->interpolate(a2.get(), b2.get(), 0.5, mid_theirs.get());
    ASSERT_NEAR(mid_ours->getX(), mid_theirs->getX(), 1e-6) << i;
    ASSERT_NEAR(mid_ours->getY(), mid_theirs->getY(), 1e-6) << i;
    ASSERT_NEAR(wheelchair_hw::normalizeAngle(mid_ours->getYaw() - mid_theirs->getYaw()), 0.0, 1e-6) << i;
  }
}

TEST(OmplPlanner, ClosedWallIsUnreachableWithinTheTimeLimit) {
  const Costmap costmap(room(true, 0.0));
  OmplPlanner::Options o;
  o.time_limit_s = 0.3;
  const OmplPlanner::Result r = OmplPlanner(o).plan(costmap, {2.0, 4.0, 0.0}, {10.0, 4.0, 0.0});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("no path"), std::string::npos) << r.reason;
  EXPECT_LT(r.time_s, 0.3 + 0.1);
}

TEST(OmplPlanner, OutOfTimeItTakesTheGridPathWhenTheFootprintFitsAllAlong) {
  const Costmap costmap(room(true, 1.0));  // 0.35 m wider than the chair
  const Pose2D start{2.0, 2.0, 0.0}, goal{10.0, 6.0, M_PI / 2};
  OmplPlanner::Options o;
  o.time_limit_s = 1e-4;  // no time left for the search
  o.guide_fallback = false;
  const OmplPlanner::Result none = OmplPlanner(o).plan(costmap, start, goal);
  EXPECT_FALSE(none.ok);
  EXPECT_TRUE(none.timed_out);
  EXPECT_NE(none.reason.find("no path found within"), std::string::npos) << none.reason;
  o.guide_fallback = true;
  const OmplPlanner::Result r = OmplPlanner(o).plan(costmap, start, goal);
  expectValidPath(costmap, r, start, goal);
  EXPECT_TRUE(r.timed_out);
  EXPECT_TRUE(r.from_guide);
  // Every step between poses, turns included, keeps the footprint clear.
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const Pose2D& a = r.path[i - 1];
    const Pose2D& b = r.path[i];
    const double turn = wheelchair_hw::normalizeAngle(b.theta - a.theta);
    for (int k = 1; k < 10; ++k) {
      const double t = k / 10.0;
      const Pose2D p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta + t * turn};
      ASSERT_FALSE(costmap.footprintInCollision(p)) << "between poses " << i - 1 << " and " << i;
    }
  }
}

TEST(OmplPlanner, ADoorTooNarrowForTheChairIsNotPassed) {
  const Costmap costmap(room(true, 0.5));  // the chair is 0.65 m wide
  OmplPlanner::Options o;
  o.time_limit_s = 0.3;
  EXPECT_FALSE(OmplPlanner(o).plan(costmap, {2.0, 4.0, 0.0}, {10.0, 4.0, 0.0}).ok);
}

TEST(OmplPlanner, BadGoalsAndStartsGiveReasons) {
  const Costmap costmap(room(true, 1.2));
  const OmplPlanner planner;
  EXPECT_NE(planner.plan(costmap, {2, 4, 0}, {6.0, 2.0, 0}).reason.find("goal is in an obstacle"), std::string::npos);
  EXPECT_NE(planner.plan(costmap, {2, 4, 0}, {30.0, 4.0, 0}).reason.find("goal is outside the map"), std::string::npos);
  EXPECT_NE(planner.plan(costmap, {0.2, 4, 0}, {9, 4, 0}).reason.find("start is in collision"), std::string::npos);
  EXPECT_NE(planner.plan(costmap, {2, 4, 0}, {NAN, 4, 0}).reason.find("not finite"), std::string::npos);
}

TEST(OmplPlanner, UnknownGoalsFollowTheOption) {
  OccupancyGrid g = room(false, 0.0);
  for (int x = 180; x < 238; ++x) {
    for (int y = 2; y < 158; ++y) g.set(x, y, OccupancyGrid::kUnknown);
  }
  const Costmap costmap(g);
  const Pose2D start{2.0, 4.0, 0.0}, goal{10.0, 4.0, 0.0};
  OmplPlanner::Options o;
  o.allow_unknown = false;
  EXPECT_FALSE(OmplPlanner(o).plan(costmap, start, goal).ok);
  o.allow_unknown = true;
  EXPECT_TRUE(OmplPlanner(o).plan(costmap, start, goal).ok);
}

TEST(OmplPlanner, BadOptionsAndNamesThrow) {
  OmplPlanner::Options o;
  o.time_limit_s = 0.0;
  EXPECT_THROW(OmplPlanner{o}, std::invalid_argument);
  EXPECT_THROW(OmplPlanner::algorithmByName("rrt_connect_fast"), std::invalid_argument);
  EXPECT_EQ(OmplPlanner::spaceByName("reeds_shepp"), OmplPlanner::Space::kReedsShepp);
}

}  // namespace
}  // namespace wheelchair_nav
