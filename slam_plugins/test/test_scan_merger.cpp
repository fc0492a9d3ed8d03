#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "slam_plugins/scan_merger.h"

using slam_plugins::ScanMerger;
using wheelchair_hw::Pose2D;
using wheelchair_hw::Scan;

namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr float kInf = std::numeric_limits<float>::infinity();

// A 180 deg scan of `beams` beams from a sensor at (x, y, yaw) in base_link, every range `range`.
Scan halfScan(const std::string& name, double x, double y, double yaw, int beams, float range, double stamp) {
  Scan s;
  s.stamp = stamp;
  s.mount.name = name;
  s.mount.x = x;
  s.mount.y = y;
  s.mount.yaw = yaw;
  s.mount.fov = M_PI;
  s.mount.beams = beams;
  s.mount.min_range = 0.1;
  s.mount.max_range = 10.0;
  s.angle_min = -0.5 * M_PI;
  s.angle_increment = M_PI / (beams - 1);
  s.ranges.assign(static_cast<std::size_t>(beams), range);
  return s;
}

// 4 bins of 90 deg: -180 (back), -90 (right), 0 (front), 90 (left).
ScanMerger::Options quarters() {
  ScanMerger::Options o;
  o.angle_min = -M_PI;
  o.angle_max = M_PI;
  o.angle_increment = 0.5 * M_PI;
  o.range_min = 0.0;
  o.range_max = 20.0;
  o.max_age = 0.5;
  return o;
}
}  // namespace

TEST(ScanMerger, BinsOfAFullCircleWrap) {
  ScanMerger m(quarters(), 1);
  EXPECT_TRUE(m.fullCircle());
  EXPECT_EQ(m.beams(), 4u);
  std::size_t b;
  ASSERT_TRUE(m.binOf(0.0, b));
  EXPECT_EQ(b, 2u);
  ASSERT_TRUE(m.binOf(M_PI, b));
  EXPECT_EQ(b, 0u);
  ASSERT_TRUE(m.binOf(-M_PI + 0.1, b));
  EXPECT_EQ(b, 0u);
  ASSERT_TRUE(m.binOf(0.5 * M_PI - 0.7, b));  // nearer +90 than 0
  EXPECT_EQ(b, 3u);
  ASSERT_TRUE(m.binOf(5.0 * M_PI / 2.0, b));  // any multiple of 2 pi
  EXPECT_EQ(b, 3u);
}

TEST(ScanMerger, PartialFieldOfViewIncludesBothEnds) {
  ScanMerger::Options o;
  o.angle_min = -0.5 * M_PI;
  o.angle_max = 0.5 * M_PI;
  o.angle_increment = 10.0 * kDeg;
  ScanMerger m(o, 1);
  EXPECT_FALSE(m.fullCircle());
  EXPECT_EQ(m.beams(), 19u);
  std::size_t b;
  ASSERT_TRUE(m.binOf(-0.5 * M_PI - 4.0 * kDeg, b));
  EXPECT_EQ(b, 0u);
  ASSERT_TRUE(m.binOf(0.5 * M_PI + 4.0 * kDeg, b));
  EXPECT_EQ(b, 18u);
  EXPECT_FALSE(m.binOf(0.5 * M_PI + 6.0 * kDeg, b));
  EXPECT_FALSE(m.binOf(M_PI, b));
}

TEST(ScanMerger, TwoSensorsFacingOppositeWays) {
  // Front sensor at (0.5, 0) looking forward sees 2 m everywhere; back sensor
  // at (-0.3, 0) looking backward sees 1 m everywhere. 3 beams each: -90, 0, +90.
  ScanMerger m(quarters(), 2);
  m.setScan(0, halfScan("front", 0.5, 0.0, 0.0, 3, 2.0f, 10.0));
  m.setScan(1, halfScan("back", -0.3, 0.0, M_PI, 3, 1.0f, 10.0));
  ScanMerger::Summary s;
  const Scan out = m.merge(10.0, std::nullopt, &s);
  EXPECT_EQ(s.inputs_used, 2u);
  EXPECT_EQ(s.returns, 6u);
  ASSERT_EQ(out.ranges.size(), 4u);
  EXPECT_DOUBLE_EQ(out.stamp, 10.0);
  EXPECT_EQ(out.mount.name, "merged");
  EXPECT_DOUBLE_EQ(out.mount.x, 0.0);
  EXPECT_DOUBLE_EQ(out.angle_min, -M_PI);
  // Front: forward beam ends at (2.5, 0): bin 0 deg, range 2.5.
  EXPECT_NEAR(out.ranges[2], 2.5, 1e-6);
  // Back: backward beam ends at (-1.3, 0): bin 180 deg, range 1.3.
  EXPECT_NEAR(out.ranges[0], 1.3, 1e-6);
  // Left: front's +90 beam ends at (0.5, 2) (hypot 2.06), back's -90 beam
  // (its right is base_link's left) at (-0.3, 1) (hypot 1.044): the nearest wins.
  EXPECT_NEAR(out.ranges[3], std::hypot(0.3, 1.0), 1e-6);
  EXPECT_NEAR(out.ranges[1], std::hypot(0.3, 1.0), 1e-6);
}

TEST(ScanMerger, StaleInputLeavesItsBinsInfiniteButStillMerges) {
  ScanMerger m(quarters(), 2);
  m.setScan(0, halfScan("front", 0.5, 0.0, 0.0, 3, 2.0f, 10.0));
  m.setScan(1, halfScan("back", -0.3, 0.0, M_PI, 3, 1.0f, 10.0));
  // Only the front sensor goes on: at 11 s the back scan (10 s) is 1 s old.
  m.setScan(0, halfScan("front", 0.5, 0.0, 0.0, 3, 2.0f, 11.0));
  ScanMerger::Summary s;
  const Scan out = m.merge(11.0, std::nullopt, &s);
  EXPECT_EQ(s.inputs_used, 1u);
  EXPECT_EQ(s.stale_inputs, 1u);
  EXPECT_NEAR(out.ranges[2], 2.5, 1e-6);
  EXPECT_NEAR(out.ranges[3], std::hypot(0.5, 2.0), 1e-6);
  EXPECT_NEAR(out.ranges[1], std::hypot(0.5, 2.0), 1e-6);
  EXPECT_EQ(out.ranges[0], kInf);  // behind: nobody looks there now
}

TEST(ScanMerger, InputThatNeverArrivedIsCountedMissing) {
  ScanMerger m(quarters(), 3);
  m.setScan(1, halfScan("front", 0.5, 0.0, 0.0, 3, 2.0f, 5.0));
  ScanMerger::Summary s;
  m.merge(5.0, std::nullopt, &s);
  EXPECT_EQ(s.missing_inputs, 2u);
  EXPECT_EQ(s.inputs_used, 1u);
  EXPECT_TRUE(m.hasScan(1));
  EXPECT_FALSE(m.hasScan(0));
  EXPECT_DOUBLE_EQ(m.newestStamp(), 5.0);
  EXPECT_THROW(m.setScan(3, halfScan("x", 0, 0, 0, 3, 1.0f, 1.0)), std::out_of_range);
}

TEST(ScanMerger, NoReturnBeamsAreInfiniteAndUnseenBinsCanBeNaN) {
  ScanMerger::Options o = quarters();
  o.unseen_bins = ScanMerger::UnseenBins::kNaN;
  ScanMerger m(o, 1);
  Scan front = halfScan("front", 0.5, 0.0, 0.0, 3, 2.0f, 1.0);
  front.ranges[2] = kInf;                                   // left: no return
  front.ranges[1] = std::numeric_limits<float>::quiet_NaN();  // forward: a broken reading
  m.setScan(0, front);
  const Scan out = m.merge(1.0);
  EXPECT_NEAR(out.ranges[1], std::hypot(0.5, 2.0), 1e-6);  // right: a return
  EXPECT_EQ(out.ranges[3], kInf);                          // left: looked, saw nothing
  EXPECT_TRUE(std::isnan(out.ranges[2]));                  // forward: no valid beam
  EXPECT_TRUE(std::isnan(out.ranges[0]));                  // behind: nobody looks
}

TEST(ScanMerger, NearestReturnPerBinAndRangeLimits) {
  ScanMerger::Options o;
  o.angle_min = -M_PI;
  o.angle_max = M_PI;
  o.angle_increment = 1.0 * kDeg;
  o.range_min = 0.6;
  o.range_max = 3.0;
  ScanMerger m(o, 2);
  EXPECT_EQ(m.beams(), 360u);
  // Two sensors at the origin looking forward: one sees 2 m, the other 1 m.
  m.setScan(0, halfScan("a", 0.0, 0.0, 0.0, 181, 2.0f, 1.0));
  m.setScan(1, halfScan("b", 0.0, 0.0, 0.0, 181, 1.0f, 1.0));
  Scan out = m.merge(1.0);
  std::size_t ahead;
  ASSERT_TRUE(m.binOf(0.0, ahead));
  EXPECT_NEAR(out.ranges[ahead], 1.0, 1e-6);
  // Below range_min (0.5 < 0.6) and above range_max (4 > 3): no return in the bin.
  m.setScan(0, halfScan("a", 0.0, 0.0, 0.0, 181, 0.5f, 2.0));
  m.setScan(1, halfScan("b", 0.0, 0.0, 0.0, 181, 4.0f, 2.0));
  out = m.merge(2.0);
  EXPECT_EQ(out.ranges[ahead], kInf);
}

TEST(ScanMerger, MotionCompensationMovesOlderScansToTheMergeStamp) {
  ScanMerger m(quarters(), 2);
  // Sensor 0 at the origin at 10.0 s, the chair then at x = 0 in odom; a wall 3 m ahead.
  m.setScan(0, halfScan("front", 0.0, 0.0, 0.0, 3, 3.0f, 10.0), Pose2D(0.0, 0.0, 0.0));
  // Sensor 1 at 10.1 s, looking back, the chair now at x = 0.2 in odom.
  m.setScan(1, halfScan("back", 0.0, 0.0, M_PI, 3, 1.0f, 10.1), Pose2D(0.2, 0.0, 0.0));
  ScanMerger::Summary s;
  Scan out = m.merge(10.1, Pose2D(0.2, 0.0, 0.0), &s);
  EXPECT_EQ(s.compensated_inputs, 2u);
  EXPECT_NEAR(out.ranges[2], 2.8, 1e-6);  // the wall is 0.2 m nearer now
  EXPECT_NEAR(out.ranges[0], 1.0, 1e-6);
  // Turned by 90 deg since sensor 0's scan: its forward beam is now on the right.
  out = m.merge(10.1, Pose2D(0.0, 0.0, 0.5 * M_PI));
  EXPECT_NEAR(out.ranges[1], 3.0, 1e-6);
  // Without odometry at the merge stamp, no compensation.
  out = m.merge(10.1, std::nullopt, &s);
  EXPECT_EQ(s.compensated_inputs, 0u);
  EXPECT_NEAR(out.ranges[2], 3.0, 1e-6);
}

TEST(ScanMerger, BadOptionsAreNamed) {
  auto error = [](ScanMerger::Options o, std::size_t inputs = 1) -> std::string {
    try {
      ScanMerger m(o, inputs);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  ScanMerger::Options o;
  o.angle_increment = 0.0;
  EXPECT_NE(error(o).find("angle_increment"), std::string::npos);
  o = ScanMerger::Options();
  o.angle_max = o.angle_min;
  EXPECT_NE(error(o).find("angle_max"), std::string::npos);
  o = ScanMerger::Options();
  o.range_max = 0.0;
  EXPECT_NE(error(o).find("range_max"), std::string::npos);
  o = ScanMerger::Options();
  o.max_age = 0.0;
  EXPECT_NE(error(o).find("max_age"), std::string::npos);
  EXPECT_NE(error(ScanMerger::Options(), 0).find("inputs"), std::string::npos);
}

TEST(ScanMerger, MergeLatestUsesTheNewestInputsStampAndOdometry) {
  ScanMerger m(quarters(), 2);
  m.setScan(0, halfScan("front", 0.0, 0.0, 0.0, 3, 3.0f, 10.2), Pose2D(0.3, 0.0, 0.0));
  m.setScan(1, halfScan("back", 0.0, 0.0, M_PI, 3, 1.0f, 10.0), Pose2D(0.0, 0.0, 0.0));
  ScanMerger::Summary s;
  const Scan out = m.mergeLatest(&s);
  EXPECT_DOUBLE_EQ(out.stamp, 10.2);
  EXPECT_EQ(s.compensated_inputs, 2u);
  EXPECT_NEAR(out.ranges[2], 3.0, 1e-6);
  EXPECT_NEAR(out.ranges[0], 1.3, 1e-6);  // 0.3 m further behind now
}
