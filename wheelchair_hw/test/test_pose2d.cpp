#include <gtest/gtest.h>

#include "wheelchair_hw/pose2d.h"

using wheelchair_hw::normalizeAngle;
using wheelchair_hw::Pose2D;

TEST(Pose2D, ComposeAndInverseRoundTrip) {
  const Pose2D a(1.0, 2.0, 0.7), b(-0.3, 0.5, -2.9);
  const Pose2D c = a * b;
  const Pose2D back = a.inverse() * c;
  EXPECT_NEAR(back.x, b.x, 1e-12);
  EXPECT_NEAR(back.y, b.y, 1e-12);
  EXPECT_NEAR(back.theta, b.theta, 1e-12);
  const Pose2D rel = a.between(c);
  EXPECT_NEAR(rel.x, b.x, 1e-12);
  EXPECT_NEAR(rel.y, b.y, 1e-12);
  EXPECT_NEAR(rel.theta, b.theta, 1e-12);
}

TEST(Pose2D, ComposeRotatesTheChildOffset) {
  const Pose2D a(1.0, 0.0, M_PI / 2);
  const Pose2D c = a * Pose2D(2.0, 0.0, 0.0);
  EXPECT_NEAR(c.x, 1.0, 1e-12);
  EXPECT_NEAR(c.y, 2.0, 1e-12);
}

TEST(Pose2D, NormalizeAngleRange) {
  EXPECT_NEAR(normalizeAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(normalizeAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(normalizeAngle(-0.5), -0.5, 1e-15);
  EXPECT_NEAR(normalizeAngle(7.0), 7.0 - 2 * M_PI, 1e-12);
}
