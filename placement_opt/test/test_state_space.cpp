#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "placement_opt/state_space.h"

using namespace placement_opt;
using wheelchair_hw::WheelchairModel;

namespace {
// Use case 1/2's space: perimeter, orientation and FOV free, range fixed at 20 m.
StateSpace::Options useCase(int sensors) {
  StateSpace::Options o;
  o.sensors = sensors;
  return o;
}

SensorGene gene(double s, double yaw, double fov, double range = 20.0) {
  SensorGene g;
  g.s = s;
  g.yaw_deg = yaw;
  g.fov_deg = fov;
  g.range_m = range;
  return g;
}
}  // namespace

TEST(StateSpace, OrientationLimitsAreTable41) {
  const StateSpace space(useCase(1), WheelchairModel());
  const double expected[][3] = {{0.0, -90, 90},   {0.36, -90, 90}, {0.72, -90, 90}, {0.8, 0, 180},
                                {1.61, 0, 180},   {1.7, 90, 270},  {2.33, 90, 270}, {2.4, 180, 360},
                                {3.2, 180, 360}};
  for (const auto& e : expected) {
    double lo, hi;
    space.yawLimits(e[0], lo, hi);
    EXPECT_NEAR(lo, e[1], 1e-9) << "s = " << e[0];
    EXPECT_NEAR(hi, e[2], 1e-9) << "s = " << e[0];
  }
}

TEST(StateSpace, NeighboursAreTable42Steps) {
  StateSpace::Options o = useCase(1);
  o.range.free = true;  // use case 5: all four variables
  const StateSpace space(o, WheelchairModel());
  PlacementState s;
  s.sensors = {gene(1.3, 90, 100, 12)};
  const auto n = space.neighbours(s);
  ASSERT_EQ(n.size(), 8u);  // ±0.1 m, ±10°, ±10° FOV, ±2 m
  std::set<std::string> keys;
  for (const PlacementState& p : n) keys.insert(p.key());
  for (const SensorGene& g : {gene(1.4, 90, 100, 12), gene(1.2, 90, 100, 12), gene(1.3, 100, 100, 12),
                              gene(1.3, 80, 100, 12), gene(1.3, 90, 110, 12), gene(1.3, 90, 90, 12),
                              gene(1.3, 90, 100, 14), gene(1.3, 90, 100, 10)}) {
    PlacementState e;
    e.sensors = {g};
    EXPECT_TRUE(keys.count(e.key())) << e.describe();
  }
  // Two sensors: twice as many.
  StateSpace::Options o2 = o;
  o2.sensors = 2;
  const StateSpace two(o2, WheelchairModel());
  PlacementState t;
  t.sensors = {gene(0.3, 0, 100, 12), gene(2.0, 180, 100, 12)};
  EXPECT_EQ(two.neighbours(t).size(), 16u);
}

TEST(StateSpace, LimitsAndCornersCutTheNeighbourhood) {
  const StateSpace space(useCase(1), WheelchairModel());
  PlacementState s;
  s.sensors = {gene(0.7, 90, 180)};  // front edge, at its orientation and FOV limits
  const auto n = space.neighbours(s);
  // s ± 0.1 (0.8 is on the left side: orientation 90 still allowed), yaw - 10, FOV - 10.
  EXPECT_EQ(n.size(), 4u);
  for (const PlacementState& p : n) EXPECT_TRUE(space.check(p).empty()) << p.describe();
  // Round the corner the orientation is kept within the new side's limits.
  PlacementState c;
  c.sensors = {gene(0.7, -90, 100)};
  bool moved = false;
  for (const PlacementState& p : space.neighbours(c)) {
    if (std::fabs(p.sensors[0].s - 0.8) < 1e-9) {
      EXPECT_NEAR(p.sensors[0].yaw_deg, 0.0, 1e-9);  // -90 is not allowed on the left side
      moved = true;
    }
  }
  EXPECT_TRUE(moved);
  // The perimeter wraps: from 0.0 the previous position is 3.2 (right side).
  PlacementState w;
  w.sensors = {gene(0.0, 0, 100)};
  bool wrapped = false;
  for (const PlacementState& p : space.neighbours(w)) wrapped = wrapped || std::fabs(p.sensors[0].s - 3.2) < 1e-9;
  EXPECT_TRUE(wrapped);
}

TEST(StateSpace, PermutedSensorsAreOneState) {
  PlacementState a, b;
  a.sensors = {gene(0.3, 0, 100), gene(2.0, 180, 120)};
  b.sensors = {gene(2.0, 180, 120), gene(0.3, 0, 100)};
  EXPECT_EQ(a.key(), b.key());
  const StateSpace space(useCase(2), WheelchairModel());
  EXPECT_NEAR(space.snap(b).sensors[0].s, 0.3, 1e-9);
}

TEST(StateSpace, RandomStatesAreValidAndOnTheGrid) {
  StateSpace::Options o = useCase(2);
  o.fov.max = 120.0;  // use case 4
  o.forbidden = {{0.2, 0.5}};  // the user's legs, front middle
  const StateSpace space(o, WheelchairModel());
  std::mt19937_64 rng(3);
  for (int i = 0; i < 500; ++i) {
    const PlacementState s = space.random(rng);
    ASSERT_TRUE(space.check(s).empty()) << space.check(s);
    for (const SensorGene& g : s.sensors) {
      EXPECT_FALSE(g.s > 0.2 - 1e-9 && g.s < 0.5 + 1e-9);
      EXPECT_LE(g.fov_deg, 120.0);
      EXPECT_NEAR(std::fmod(g.yaw_deg + 720.0, 10.0), 0.0, 1e-9);
    }
    EXPECT_EQ(space.snap(s).key(), s.key());
  }
}

TEST(StateSpace, MountsFollowThePerimeter) {
  const StateSpace space(useCase(1), WheelchairModel());
  PlacementState s;
  s.sensors = {gene(1.3, 90, 180)};  // the dissertation's Fig. 4.18
  wheelchair_hw::SensorMount base;
  const auto m = space.mounts(s, base);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(m[0].x, 0.545 - 0.58, 1e-9);
  EXPECT_NEAR(m[0].y, 0.36, 1e-9);
  EXPECT_NEAR(m[0].yaw, M_PI / 2, 1e-9);
  EXPECT_NEAR(m[0].fov, M_PI, 1e-9);
  EXPECT_EQ(m[0].beams, 361);
  EXPECT_EQ(m[0].max_range, 20.0);
}

TEST(StateSpace, BadOptionsAreRefused) {
  const WheelchairModel model;
  StateSpace::Options o = useCase(0);
  EXPECT_THROW(StateSpace(o, model), std::invalid_argument);
  o = useCase(1);
  o.fov.min = 150;
  o.fov.max = 100;
  EXPECT_THROW(StateSpace(o, model), std::invalid_argument);
  o = useCase(1);
  o.forbidden = {{0.0, 3.22}};
  EXPECT_THROW(StateSpace(o, model), std::invalid_argument);
  o = useCase(5);
  EXPECT_THROW(StateSpace(o, model), std::invalid_argument);
}
