#include <gtest/gtest.h>

#include <cmath>

#include "wheelchair_hw/diff_drive_odometry.h"

using wheelchair_hw::DiffDriveOdometry;
using wheelchair_hw::WheelState;

namespace {

WheelState ticks(double stamp, int64_t l, int64_t r) {
  WheelState s;
  s.stamp = stamp;
  s.left_ticks = l;
  s.right_ticks = r;
  s.has_ticks = true;
  return s;
}

DiffDriveOdometry::Options opts(int bits = 32) {
  DiffDriveOdometry::Options o;
  o.ticks_per_revolution = 1000;
  o.counter_bits = bits;
  return o;
}

const double kCircumference = M_PI * 0.368;

}  // namespace

TEST(DiffDriveOdometry, DefaultsAreTheChairs) {
  const DiffDriveOdometry::Options o = DiffDriveOdometry::Options::fromModel(wheelchair_hw::WheelchairModel());
  EXPECT_DOUBLE_EQ(o.wheel_separation, 0.572);
  EXPECT_DOUBLE_EQ(o.wheel_diameter, 0.368);
}

TEST(DiffDriveOdometry, StraightLine) {
  DiffDriveOdometry odo(opts());
  EXPECT_TRUE(odo.update(ticks(0.0, 500, -200)));  // reference only
  EXPECT_DOUBLE_EQ(odo.pose().x, 0.0);
  for (int i = 1; i <= 100; ++i) odo.update(ticks(0.01 * i, 500 + 10 * i, -200 + 10 * i));
  // 1000 ticks = one revolution on each wheel.
  EXPECT_NEAR(odo.pose().x, kCircumference, 1e-9);
  EXPECT_NEAR(odo.pose().y, 0.0, 1e-12);
  EXPECT_NEAR(odo.pose().theta, 0.0, 1e-12);
  EXPECT_NEAR(odo.linearVelocity(), kCircumference, 1e-9);
  EXPECT_NEAR(odo.angularVelocity(), 0.0, 1e-12);
  EXPECT_NEAR(odo.distance(), kCircumference, 1e-9);
}

TEST(DiffDriveOdometry, TurnInPlaceCounterClockwise) {
  DiffDriveOdometry odo(opts());
  odo.update(ticks(0.0, 0, 0));
  // Right forward, left back: counter-clockwise (REP-103 positive yaw).
  // A quarter turn: each wheel travels (pi/2) * separation/2.
  const double arc = 0.5 * M_PI * 0.572 / 2;
  const double total = arc / kCircumference * 1000;  // ticks
  const int steps = 50;
  for (int i = 1; i <= steps; ++i) {
    const int64_t t = std::llround(total * i / steps);
    odo.update(ticks(0.02 * i, -t, t));
  }
  const double achieved = 2.0 * std::llround(total) * kCircumference / 1000 / 0.572;
  EXPECT_NEAR(odo.pose().theta, achieved, 1e-9);
  EXPECT_NEAR(odo.pose().theta, M_PI / 2, 0.01);
  EXPECT_NEAR(odo.pose().x, 0.0, 1e-9);
  EXPECT_NEAR(odo.pose().y, 0.0, 1e-9);
  EXPECT_GT(odo.angularVelocity(), 0.0);
}

TEST(DiffDriveOdometry, ArcMatchesTheCircle) {
  DiffDriveOdometry odo(opts());
  odo.update(ticks(0.0, 0, 0));
  // Constant wheel speeds: a circle of radius R = b/2 (r+l)/(r-l).
  for (int i = 1; i <= 1000; ++i) odo.update(ticks(0.01 * i, 2 * i, 3 * i));
  const double dl = 2000 * kCircumference / 1000, dr = 3000 * kCircumference / 1000;
  const double th = (dr - dl) / 0.572;
  const double R = 0.572 / 2 * (dr + dl) / (dr - dl);
  EXPECT_NEAR(odo.pose().theta, wheelchair_hw::normalizeAngle(th), 1e-9);
  EXPECT_NEAR(odo.pose().x, R * std::sin(th), 1e-5);
  EXPECT_NEAR(odo.pose().y, R * (1 - std::cos(th)), 1e-5);
}

TEST(DiffDriveOdometry, UnwrapsSixteenBitCounters) {
  DiffDriveOdometry odo(opts(16));
  // Raw 16-bit counts as the controller sends them (sign-extended int16).
  int64_t l = 32000, r = -32000;
  odo.update(ticks(0.0, l, r));
  int64_t total = 0;
  for (int i = 1; i <= 100; ++i) {
    total += 100;
    auto wrap16 = [](int64_t v) { return static_cast<int64_t>(static_cast<int16_t>(static_cast<uint16_t>(v))); };
    odo.update(ticks(0.01 * i, wrap16(l + total), wrap16(r - total)));
  }
  // Left went +10000 ticks through the +32767 -> -32768 wrap, right -10000 through the other.
  const double dl = 10000 * kCircumference / 1000, dr = -dl;
  EXPECT_NEAR(odo.pose().theta, wheelchair_hw::normalizeAngle((dr - dl) / 0.572), 1e-9);
  EXPECT_NEAR(odo.distance(), 0.0, 1e-9);  // turned in place
  EXPECT_EQ(DiffDriveOdometry::wrapDelta(-32768, 32767, 16), 1);
  EXPECT_EQ(DiffDriveOdometry::wrapDelta(32767, -32768, 16), -1);
  EXPECT_EQ(DiffDriveOdometry::wrapDelta(0, 65535, 16), 1);  // unsigned counter
  EXPECT_EQ(DiffDriveOdometry::wrapDelta(5, 3, 16), 2);
  EXPECT_EQ(DiffDriveOdometry::wrapDelta(INT32_MIN, INT32_MAX, 32), 1);
  EXPECT_EQ(DiffDriveOdometry::wrapDelta(10, 3, 64), 7);
}

TEST(DiffDriveOdometry, WrappedStraightLineEqualsUnwrapped) {
  DiffDriveOdometry wrapped(opts(16)), plain(opts(64));
  for (int i = 0; i <= 300; ++i) {
    const int64_t t = 65000 + 37 * i;
    wrapped.update(ticks(0.01 * i, t & 0xFFFF, t & 0xFFFF));
    plain.update(ticks(0.01 * i, t, t));
  }
  EXPECT_NEAR(wrapped.pose().x, plain.pose().x, 1e-12);
  EXPECT_NEAR(wrapped.pose().x, 300 * 37 * kCircumference / 1000, 1e-9);
}

TEST(DiffDriveOdometry, VelocitiesWhenNoTicks) {
  DiffDriveOdometry odo(opts());
  WheelState s;
  s.has_velocities = true;
  s.left_velocity = s.right_velocity = 1.0;  // rad/s -> 0.184 m/s
  for (int i = 0; i <= 100; ++i) {
    s.stamp = 0.01 * i;
    odo.update(s);
  }
  EXPECT_NEAR(odo.pose().x, 0.184, 1e-9);
  EXPECT_NEAR(odo.linearVelocity(), 0.184, 1e-12);
}

TEST(DiffDriveOdometry, IgnoresEmptyAndBackwardReadings) {
  DiffDriveOdometry odo(opts());
  EXPECT_FALSE(odo.update(WheelState()));
  EXPECT_TRUE(odo.update(ticks(1.0, 0, 0)));
  EXPECT_FALSE(odo.update(ticks(0.5, 100, 100)));
  EXPECT_TRUE(odo.update(ticks(1.1, 100, 100)));
  EXPECT_NEAR(odo.pose().x, 100 * kCircumference / 1000, 1e-12);
}
