#include "wheelchair_nav/dubins_curve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace wheelchair_nav {
namespace {

using wheelchair_hw::Pose2D;

void expectAt(const Pose2D& p, const Pose2D& want, double tol) {
  EXPECT_NEAR(p.x, want.x, tol);
  EXPECT_NEAR(p.y, want.y, tol);
  EXPECT_NEAR(wheelchair_hw::normalizeAngle(p.theta - want.theta), 0.0, tol);
}

TEST(DubinsCurve, StraightAheadIsAStraight) {
  const DubinsCurve c = DubinsCurve::shortest({1.0, 2.0, 0.0}, {6.0, 2.0, 0.0}, 0.6);
  EXPECT_NEAR(c.length(), 5.0, 1e-9);
  EXPECT_NEAR(c.lengths()[0], 0.0, 1e-9);
  EXPECT_NEAR(c.lengths()[2], 0.0, 1e-9);
  expectAt(c.at(2.5), {3.5, 2.0, 0.0}, 1e-9);
}

TEST(DubinsCurve, AHalfCircleLeftOrRight) {
  const double r = 0.5;
  const DubinsCurve left = DubinsCurve::shortest({0.0, 0.0, 0.0}, {0.0, 2.0 * r, M_PI}, r);
  EXPECT_NEAR(left.length(), M_PI * r, 1e-9);
  EXPECT_EQ(left.segments()[0], DubinsCurve::Segment::kLeft);
  expectAt(left.at(0.5 * M_PI * r), {r, r, M_PI / 2}, 1e-9);
  const DubinsCurve right = DubinsCurve::shortest({0.0, 0.0, 0.0}, {0.0, -2.0 * r, M_PI}, r);
  EXPECT_NEAR(right.length(), M_PI * r, 1e-9);
  expectAt(right.at(0.5 * M_PI * r), {r, -r, -M_PI / 2}, 1e-9);
}

TEST(DubinsCurve, BackwardsNeedsALoop) {
  // One metre straight behind, same heading: no reversing, so the chair
  // loops round (RLR or LRL for a close goal, more than a circle's half).
  const double r = 0.6;
  const DubinsCurve c = DubinsCurve::shortest({0.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}, r);
  EXPECT_GT(c.length(), M_PI * r);
  expectAt(c.at(c.length()), {-1.0, 0.0, 0.0}, 1e-6);
}

TEST(DubinsCurve, EveryCurveEndsAtItsGoalAndIsNoShorterThanTheChord) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-5.0, 5.0), yaw(-M_PI, M_PI), radius(0.2, 2.0);
  for (int i = 0; i < 20000; ++i) {
    const Pose2D a{xy(rng), xy(rng), yaw(rng)}, b{xy(rng), xy(rng), yaw(rng)};
    const double r = radius(rng);
    const DubinsCurve c = DubinsCurve::shortest(a, b, r);
    ASSERT_GE(c.length() + 1e-9, std::hypot(b.x - a.x, b.y - a.y)) << i;
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(c.lengths()[k], 0.0);
      if (c.segments()[k] != DubinsCurve::Segment::kStraight) {
        ASSERT_LE(c.lengths()[k], 2.0 * M_PI * r + 1e-9);
      }
    }
    const Pose2D end = c.at(c.length());
    ASSERT_NEAR(end.x, b.x, 1e-5) << i;
    ASSERT_NEAR(end.y, b.y, 1e-5) << i;
    ASSERT_NEAR(wheelchair_hw::normalizeAngle(end.theta - b.theta), 0.0, 1e-5) << i;
  }
}

// The cases that made OMPL 1.5's DubinsStateSpace abort: near-equal poses and
// goals a rounding error off a circle's tangent.
TEST(DubinsCurve, NearEqualPosesGiveShortCurves) {
  const double r = 0.6;
  const Pose2D a{1.25, -3.5, 0.7};
  EXPECT_EQ(DubinsCurve::shortest(a, a, r).length(), 0.0);
  for (double e : {1e-12, 1e-10, 1e-8, 1e-6, 1e-4}) {
    for (double dth : {0.0, e, -e}) {
      const Pose2D ahead{a.x + e * std::cos(a.theta), a.y + e * std::sin(a.theta), a.theta + dth};
      const DubinsCurve c = DubinsCurve::shortest(a, ahead, r);
      // Straight ahead: a short straight. Turned as well: short only within
      // the rounding tolerance, else a loop (Dubins distance is not continuous).
      if (dth == 0.0 || e < 1e-6) {
        EXPECT_LT(c.length(), 2.0 * e) << e << " " << dth;
      }
      EXPECT_LT(c.length(), 2.0 * M_PI * r + 4.0 * r) << e << " " << dth;
      expectAt(c.at(c.length()), ahead, 1e-6);
    }
  }
  // On the left circle through a, a quarter round: exactly one arc.
  const Pose2D quarter{a.x + r * (std::sin(a.theta + M_PI / 2) - std::sin(a.theta)),
                       a.y - r * (std::cos(a.theta + M_PI / 2) - std::cos(a.theta)), a.theta + M_PI / 2};
  EXPECT_NEAR(DubinsCurve::shortest(a, quarter, r).length(), 0.5 * M_PI * r, 1e-6);
}

TEST(DubinsCurve, AtClampsToTheCurve) {
  const DubinsCurve c = DubinsCurve::shortest({0.0, 0.0, 0.0}, {3.0, 1.0, 1.0}, 0.5);
  expectAt(c.at(-1.0), {0.0, 0.0, 0.0}, 1e-12);
  expectAt(c.at(c.length() + 5.0), c.at(c.length()), 1e-12);
}

TEST(DubinsCurve, BadInputThrows) {
  EXPECT_THROW(DubinsCurve::shortest({0, 0, 0}, {1, 0, 0}, 0.0), std::invalid_argument);
  EXPECT_THROW(DubinsCurve::shortest({0, 0, 0}, {1, 0, 0}, -1.0), std::invalid_argument);
  EXPECT_THROW(DubinsCurve::shortest({0, 0, 0}, {NAN, 0, 0}, 1.0), std::invalid_argument);
  EXPECT_THROW(DubinsCurve::shortest({INFINITY, 0, 0}, {1, 0, 0}, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace wheelchair_nav
