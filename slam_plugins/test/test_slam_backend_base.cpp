#include <gtest/gtest.h>

#include <cmath>

#include "slam_plugins/slam_backend_base.h"

using namespace slam_plugins;
using wheelchair_hw::Pose2D;
using wheelchair_hw::Scan;
using wheelchair_hw::SensorMount;

namespace {
// A fake backend: "matching" moves the prediction by a fixed correction, and
// it can pretend to revise the past by shifting every keyframe.
class FakeBackend : public SlamBackendBase {
 public:
  std::string name() const override { return "fake"; }
  wheelchair_hw::OccupancyGrid map() const override { return {}; }
  std::vector<PointCloud> integrated, tracked;
  Pose2D correction{0.01, 0.0, 0.0};
  double revise_shift = 0.0;

 protected:
  void configureBackend(const SlamConfig& config) override { config.backendReader().allowOnly({}); }
  Pose2D integrate(const PointCloud& cloud, const Pose2D& predicted, const Pose2D&) override {
    integrated.push_back(cloud);
    return predicted * correction;
  }
  Pose2D track(const PointCloud& cloud, const Pose2D& predicted, const Pose2D&) override {
    tracked.push_back(cloud);
    return predicted;
  }
  std::vector<Pose2D> revisedKeyframes() const override {
    std::vector<Pose2D> out = onlineKeyframes();
    for (Pose2D& p : out) p.x += revise_shift;
    return out;
  }
};

Scan makeScan(const std::string& name, double stamp, double range, double mount_x = 0.0, double mount_yaw = 0.0) {
  Scan s;
  s.stamp = stamp;
  s.mount.name = name;
  s.mount.x = mount_x;
  s.mount.yaw = mount_yaw;
  s.mount.max_range = 10.0;
  s.angle_min = -0.1;
  s.angle_increment = 0.1;
  s.ranges = {static_cast<float>(range), static_cast<float>(range), static_cast<float>(range)};
  return s;
}

SlamConfig config() {
  SlamConfig c;
  c.plugin = "fake";
  return c;
}
}  // namespace

TEST(SlamBackendBase, IntegratesOnlyAfterTheMotionThresholds) {
  FakeBackend b;
  b.configure(config());
  // First scan integrates at once.
  EXPECT_TRUE(b.addScan(makeScan("l", 0.0, 2.0), {0, 0, 0}));
  // 0.4 m and 0.2 rad: below 0.5 m / 0.25 rad.
  EXPECT_FALSE(b.addScan(makeScan("l", 0.1, 2.0), {0.4, 0, 0.2}));
  EXPECT_TRUE(b.addScan(makeScan("l", 0.2, 2.0), {0.5, 0, 0.0}));
  EXPECT_TRUE(b.addScan(makeScan("l", 0.3, 2.0), {0.5, 0, 0.25}));
  EXPECT_EQ(b.cost().integrations, 3u);
  EXPECT_EQ(b.cost().scans, 4u);
  EXPECT_EQ(b.tracked.size(), 1u);
}

TEST(SlamBackendBase, PredictsWithOdometryAndKeepsOnePosePerScan) {
  FakeBackend b;
  b.configure(config());
  b.addScan(makeScan("l", 0.0, 2.0), {1, 2, 0});
  // The map starts at the first odometry pose, corrected by the fake match.
  EXPECT_NEAR(b.pose().x, 1.01, 1e-12);
  b.addScan(makeScan("l", 0.1, 2.0), {1.2, 2, 0});
  EXPECT_NEAR(b.pose().x, 1.21, 1e-12);  // odometry delta from the corrected pose
  // map -> odom carries the correction.
  EXPECT_NEAR(b.mapToOdom().x, 0.01, 1e-12);
  const auto t = b.trajectory();
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[1].stamp, 0.1);
  EXPECT_NEAR(t[1].pose.x, 1.21, 1e-12);
  // Revising a keyframe moves the scans hanging off it.
  b.revise_shift = 0.5;
  const auto r = b.trajectory();
  EXPECT_NEAR(r[0].pose.x, 1.51, 1e-12);
  EXPECT_NEAR(r[1].pose.x, 1.71, 1e-12);
}

TEST(SlamBackendBase, MergesTheLatestScanOfEachSensorInBaseLink) {
  FakeBackend b;
  b.configure(config());
  // Sensor "back" faces backwards, 0.5 m behind base_link.
  b.addScan(makeScan("front", 0.00, 2.0, 0.3, 0.0), {0, 0, 0});
  b.addScan(makeScan("back", 0.05, 1.0, -0.5, M_PI), {0.1, 0, 0});
  // Move far enough: the merged cloud has both sensors, the front one seen
  // from where base_link is now (odometry moved 0.6 m since it was taken).
  ASSERT_TRUE(b.addScan(makeScan("front", 0.10, 2.0, 0.3, 0.0), {0.6, 0, 0}));
  const PointCloud& c = b.integrated.back();
  ASSERT_EQ(c.groups.size(), 2u);
  // Group 0 is "front" (its newest scan, taken now): beam 1 points straight ahead.
  EXPECT_NEAR(c.groups[0].origin.x, 0.3, 1e-12);
  EXPECT_NEAR(c.groups[0].hits[1].x, 2.3, 1e-9);
  // Group 1 is "back", taken at odometry x = 0.1: 0.5 m further back now.
  EXPECT_NEAR(c.groups[1].origin.x, -0.5 - 0.5, 1e-12);
  EXPECT_NEAR(c.groups[1].hits[1].x, -1.0 - 1.0, 1e-9);
}

TEST(SlamBackendBase, BadReadingsAndTimeGoingBackwards) {
  FakeBackend b;
  b.configure(config());
  Scan s = makeScan("l", 1.0, 2.0);
  s.ranges = {NAN, -1.0f, INFINITY, 12.0f, 3.0f};
  b.addScan(s, {0, 0, 0});
  const PointCloud& c = b.integrated.back();
  EXPECT_EQ(c.groups[0].hits.size(), 1u);    // only 3.0
  EXPECT_EQ(c.groups[0].misses.size(), 2u);  // inf and 12 > max_range 10: no return
  EXPECT_EQ(b.cost().invalid_ranges, 2u);    // NaN and -1
  EXPECT_FALSE(b.addScan(makeScan("l", 0.5, 2.0), {1, 0, 0}));
  EXPECT_EQ(b.cost().rejected_scans, 1u);
  EXPECT_EQ(b.trajectory().size(), 1u);
  EXPECT_FALSE(b.addScan(makeScan("l", 2.0, 2.0), {NAN, 0, 0}));
  EXPECT_EQ(b.cost().rejected_scans, 2u);
}

TEST(SlamBackendBase, WithoutOdometryEveryScanIsTrackedFromTheLastEstimate) {
  FakeBackend b;
  SlamConfig c = config();
  c.options.use_odometry = false;
  b.configure(c);
  b.addScan(makeScan("l", 0.0, 2.0), {5, 5, 1});  // odometry ignored
  EXPECT_NEAR(b.pose().x, 0.01, 1e-12);
  b.addScan(makeScan("l", 0.1, 2.0), {9, 9, 2});
  EXPECT_NEAR(b.pose().x, 0.01, 1e-12);
  EXPECT_EQ(b.tracked.size(), 1u);
}

TEST(SlamBackendBase, NeedsConfigureFirst) {
  FakeBackend b;
  EXPECT_THROW(b.addScan(makeScan("l", 0.0, 2.0), {0, 0, 0}), std::logic_error);
}
