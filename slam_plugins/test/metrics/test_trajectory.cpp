// Trajectory: sorting with a count, nearest look-up (evo's rule),
// interpolation, association.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "slam_plugins/trajectory.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/test_scratch_dir.h"
#include "wheelchair_hw/tum_file.h"

using slam_plugins::Trajectory;
using wheelchair_hw::StampedPose;

namespace {

Trajectory atStamps(const std::vector<double>& stamps) {
  std::vector<StampedPose> p;
  for (double t : stamps) p.push_back({t, {t, 2 * t, 0.0}});
  return Trajectory(p);
}

}  // namespace

TEST(Trajectory, SortsBackwardStampsAndCountsThem) {
  const Trajectory t = atStamps({0.0, 2.0, 1.0, 3.0, 2.5, 4.0});
  EXPECT_EQ(t.backwardSteps(), 2u);
  ASSERT_EQ(t.size(), 6u);
  for (std::size_t i = 1; i < t.size(); ++i) EXPECT_LE(t[i - 1].stamp, t[i].stamp);
  EXPECT_DOUBLE_EQ(t[2].pose.x, 2.0);  // the poses moved with their stamps
  EXPECT_EQ(atStamps({0.0, 1.0, 1.0, 2.0}).backwardSteps(), 0u);
}

TEST(Trajectory, RejectsNonFinitePoses) {
  EXPECT_THROW(Trajectory({{0.0, {0, 0, 0}}, {NAN, {0, 0, 0}}}), std::invalid_argument);
  EXPECT_THROW(Trajectory({{0.0, {0, INFINITY, 0}}}), std::invalid_argument);
}

TEST(Trajectory, NearestWithinTolerance) {
  const Trajectory t = atStamps({0.0, 1.0, 2.0});
  EXPECT_EQ(t.nearestIndex(0.4, 0.5), 0u);
  EXPECT_EQ(t.nearestIndex(0.6, 0.5), 1u);
  EXPECT_EQ(t.nearestIndex(0.5, 0.5), 0u);  // tie: the earlier
  EXPECT_EQ(t.nearestIndex(1.0, 0.0), 1u);  // exact
  EXPECT_EQ(t.nearestIndex(2.0625, 0.0625), 2u);   // tolerance inclusive
  EXPECT_EQ(t.nearestIndex(-0.0625, 0.0625), 0u);
  EXPECT_FALSE(t.nearestIndex(2.2));  // default 0.1 s
  EXPECT_FALSE(t.nearestIndex(-0.2));
  EXPECT_FALSE(t.nearestIndex(1.5));
  EXPECT_EQ(t.nearestIndex(1.05), 1u);
  EXPECT_FALSE(Trajectory().nearestIndex(0.0, 100.0));
  EXPECT_EQ(t.nearest(0.95)->stamp, 1.0);
  EXPECT_EQ(t.nearest(0.5), nullptr);
}

TEST(Trajectory, NearestAmongRepeatedStampsIsEvosChoice) {
  // Stamps 0, 1, 1, 2 (poses x = 0, 1, 10, 2): evo's searchsorted(right)
  // gives the last pose at or before the stamp, the first after it.
  const Trajectory t({{0.0, {0, 0, 0}}, {1.0, {1, 0, 0}}, {1.0, {10, 0, 0}}, {2.0, {2, 0, 0}}});
  EXPECT_EQ(t.nearestIndex(1.0, 0.1), 2u);
  EXPECT_EQ(t.nearestIndex(1.05, 0.1), 2u);
  EXPECT_EQ(t.nearestIndex(0.95, 0.1), 1u);
}

TEST(Trajectory, Interpolates) {
  const Trajectory t({{0.0, {0, 0, 0}}, {1.0, {1, 2, 0.5}}, {2.0, {1, 2, 3.0}}, {3.0, {1, 2, -3.0}},
                      {10.0, {5, 5, 0}}});
  auto p = t.interpolate(0.5, 1.0);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 0.5, 1e-12);
  EXPECT_NEAR(p->y, 1.0, 1e-12);
  EXPECT_NEAR(p->theta, 0.25, 1e-12);
  p = t.interpolate(2.5, 1.0);  // the shorter arc through ±pi
  ASSERT_TRUE(p);
  EXPECT_NEAR(std::fabs(p->theta), M_PI, 1e-12);
  p = t.interpolate(1.0, 0.0);  // on a pose: no gap needed
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->theta, 0.5);
  EXPECT_FALSE(t.interpolate(5.0, 1.0));  // gap 3..10 too long
  EXPECT_FALSE(t.interpolate(-0.1, 1.0));
  EXPECT_FALSE(t.interpolate(10.1, 1.0));
}

TEST(Trajectory, AssociatesLikeEvo) {
  std::vector<double> dense;
  for (int i = 0; i < 100; ++i) dense.push_back(0.01 * i);
  const Trajectory gt = atStamps(dense);
  const Trajectory est = atStamps({0.101, 0.5, 0.7349, 2.0});
  // The shorter drives; 2.0 is out of range; 0.7349 is 0.0049 from 0.73.
  auto pairs = Trajectory::associate(gt, est, 0.01);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0], Trajectory::IndexPair(10, 0));
  EXPECT_EQ(pairs[1], Trajectory::IndexPair(50, 1));
  EXPECT_EQ(pairs[2], Trajectory::IndexPair(73, 2));
  // Same with the roles swapped: the pairs stay (index in a, index in b).
  pairs = Trajectory::associate(est, gt, 0.01);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[1], Trajectory::IndexPair(1, 50));
  // Tighter tolerance loses 0.101 and 0.7349.
  EXPECT_EQ(Trajectory::associate(gt, est, 0.0005).size(), 1u);
  // Equal sizes: b drives.
  const Trajectory a = atStamps({0.0, 1.0}), b = atStamps({0.005, 5.0});
  pairs = Trajectory::associate(a, b, 0.01);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0], Trajectory::IndexPair(0, 0));
}

TEST(Trajectory, FromTumFile) {
  const std::string path = wheelchair_hw::testing::scratchDir() + "/t.tum";
  wheelchair_hw::TumFile::write(path, {{1.0, {1, 0, 0.5}}, {0.5, {0, 0, -0.5}}});
  const Trajectory t = Trajectory::fromTumFile(path);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.backwardSteps(), 1u);
  EXPECT_NEAR(t[0].pose.theta, -0.5, 1e-8);
  EXPECT_THROW(Trajectory::fromTumFile(path + ".missing"), wheelchair_hw::ConfigError);
}
