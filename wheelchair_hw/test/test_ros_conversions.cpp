#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "wheelchair_hw/ros_conversions.h"
#include "wheelchair_hw/urdf_writer.h"

using namespace wheelchair_hw;

namespace {
SensorMount frontMount() {
  SensorMount m;
  m.name = "front";
  m.x = 0.745;
  m.y = -0.1;
  m.z = 0.3;
  m.yaw = 0.5;
  m.fov = M_PI;
  m.min_range = 0.2;
  m.max_range = 12.0;
  m.beams = 5;
  m.rate_hz = 20.0;
  return m;
}
}  // namespace

TEST(RosConversions, QuaternionRoundTripsYaw) {
  for (double yaw : {0.0, 0.3, -1.2, M_PI - 1e-6, -M_PI + 1e-6, 3.0}) {
    const geometry_msgs::Quaternion q = yawToQuaternion(yaw);
    EXPECT_NEAR(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w, 1.0, 1e-12);
    EXPECT_NEAR(normalizeAngle(quaternionToYaw(q) - yaw), 0.0, 1e-9) << yaw;
  }
}

TEST(RosConversions, PoseAndTransformRoundTrip) {
  const Pose2D p(1.5, -2.25, 2.0);
  const geometry_msgs::Pose msg = toPoseMsg(p, 0.4);
  EXPECT_DOUBLE_EQ(msg.position.x, 1.5);
  EXPECT_DOUBLE_EQ(msg.position.y, -2.25);
  EXPECT_DOUBLE_EQ(msg.position.z, 0.4);
  const Pose2D back = fromPoseMsg(msg);
  EXPECT_DOUBLE_EQ(back.x, p.x);
  EXPECT_DOUBLE_EQ(back.y, p.y);
  EXPECT_NEAR(back.theta, p.theta, 1e-12);

  const geometry_msgs::TransformStamped t = toTransformStamped(p, ros::Time(1000.5), "odom", "base_link");
  EXPECT_EQ(t.header.frame_id, "odom");
  EXPECT_EQ(t.child_frame_id, "base_link");
  EXPECT_EQ(t.header.stamp, ros::Time(1000.5));
  const Pose2D tb = fromTransformMsg(t.transform);
  EXPECT_DOUBLE_EQ(tb.x, p.x);
  EXPECT_NEAR(tb.theta, p.theta, 1e-12);
}

TEST(RosConversions, MountTransformHangsFromBaseLink) {
  const SensorMount m = frontMount();
  const geometry_msgs::TransformStamped t = mountTransform(m, ros::Time(1000.0));
  EXPECT_EQ(t.header.frame_id, "base_link");
  EXPECT_EQ(t.child_frame_id, "front_link");
  EXPECT_DOUBLE_EQ(t.transform.translation.x, 0.745);
  EXPECT_DOUBLE_EQ(t.transform.translation.y, -0.1);
  EXPECT_DOUBLE_EQ(t.transform.translation.z, 0.3);
  EXPECT_NEAR(quaternionToYaw(t.transform.rotation), 0.5, 1e-12);
  // And back.
  const SensorMount back = mountFromTransformMsg(t.transform, "front");
  EXPECT_EQ(back.name, "front");
  EXPECT_DOUBLE_EQ(back.x, 0.745);
  EXPECT_DOUBLE_EQ(back.y, -0.1);
  EXPECT_DOUBLE_EQ(back.z, 0.3);
  EXPECT_NEAR(back.yaw, 0.5, 1e-12);
}

TEST(RosConversions, WheelTransformsMatchTheUrdf) {
  const auto wheels = wheelTransforms(0.572, 0.368, ros::Time(5.0));
  ASSERT_EQ(wheels.size(), 2u);
  EXPECT_EQ(wheels[0].header.frame_id, "base_link");
  EXPECT_EQ(wheels[0].child_frame_id, "left_wheel_link");
  EXPECT_EQ(wheels[1].child_frame_id, "right_wheel_link");
  EXPECT_DOUBLE_EQ(wheels[0].transform.translation.y, 0.286);
  EXPECT_DOUBLE_EQ(wheels[1].transform.translation.y, -0.286);
  EXPECT_DOUBLE_EQ(wheels[1].transform.translation.z, 0.184);
  // The URDF names the same links with the same joint origins.
  const std::string urdf = UrdfWriter::write(WheelchairModel(), {});
  EXPECT_NE(urdf.find("<child link=\"left_wheel_link\"/>"), std::string::npos);
  EXPECT_NE(urdf.find("<origin xyz=\"0 -0.286 0.184\""), std::string::npos) << urdf;
}

TEST(RosConversions, OdometryCarriesPoseAndBodyVelocity) {
  OdometryVariances v;
  v.x = 0.01;
  v.yaw = 0.02;
  const nav_msgs::Odometry o =
      toOdometry({1.0, 2.0, -0.5}, {0.3, -0.1}, ros::Time(1001.0), "odom", "base_link", v);
  EXPECT_EQ(o.header.frame_id, "odom");
  EXPECT_EQ(o.child_frame_id, "base_link");
  EXPECT_EQ(o.header.stamp, ros::Time(1001.0));
  EXPECT_DOUBLE_EQ(o.pose.pose.position.x, 1.0);
  EXPECT_DOUBLE_EQ(o.pose.pose.position.y, 2.0);
  EXPECT_NEAR(quaternionToYaw(o.pose.pose.orientation), -0.5, 1e-12);
  EXPECT_DOUBLE_EQ(o.twist.twist.linear.x, 0.3);
  EXPECT_DOUBLE_EQ(o.twist.twist.linear.y, 0.0);
  EXPECT_DOUBLE_EQ(o.twist.twist.angular.z, -0.1);
  EXPECT_DOUBLE_EQ(o.pose.covariance[0], 0.01);
  EXPECT_DOUBLE_EQ(o.pose.covariance[35], 0.02);
  EXPECT_DOUBLE_EQ(o.twist.covariance[0], 0.0);
}

TEST(RosConversions, ScanToLaserScanFollowsRep103AndRep117) {
  Scan s;
  s.mount = frontMount();
  s.stamp = 3.0;
  s.angle_min = s.mount.angleMin();
  s.angle_increment = s.mount.angleIncrement();
  s.scan_time = 0.05;
  const float inf = std::numeric_limits<float>::infinity();
  s.ranges = {1.0f, inf, -inf, std::numeric_limits<float>::quiet_NaN(), 11.5f};
  const sensor_msgs::LaserScan msg = toLaserScan(s, ros::Time(1003.0));
  EXPECT_EQ(msg.header.frame_id, "front_link");
  EXPECT_EQ(msg.header.stamp, ros::Time(1003.0));
  EXPECT_FLOAT_EQ(msg.angle_min, static_cast<float>(-M_PI / 2));
  EXPECT_FLOAT_EQ(msg.angle_max, static_cast<float>(M_PI / 2));
  EXPECT_FLOAT_EQ(msg.angle_increment, static_cast<float>(M_PI / 4));
  EXPECT_FLOAT_EQ(msg.range_min, 0.2f);
  EXPECT_FLOAT_EQ(msg.range_max, 12.0f);
  EXPECT_FLOAT_EQ(msg.scan_time, 0.05f);
  EXPECT_FLOAT_EQ(msg.time_increment, 0.0f);
  ASSERT_EQ(msg.ranges.size(), 5u);
  EXPECT_FLOAT_EQ(msg.ranges[0], 1.0f);
  EXPECT_TRUE(std::isinf(msg.ranges[1]) && msg.ranges[1] > 0);
  EXPECT_TRUE(std::isinf(msg.ranges[2]) && msg.ranges[2] < 0);
  EXPECT_TRUE(std::isnan(msg.ranges[3]));
  EXPECT_TRUE(msg.intensities.empty());

  const Scan back = fromLaserScan(msg, s.mount);
  EXPECT_DOUBLE_EQ(back.stamp, 1003.0);
  EXPECT_EQ(back.mount.name, "front");
  EXPECT_DOUBLE_EQ(back.mount.x, 0.745);
  EXPECT_EQ(back.mount.beams, 5);
  EXPECT_NEAR(back.mount.fov, M_PI, 1e-6);
  EXPECT_NEAR(back.mount.min_range, 0.2, 1e-6);
  EXPECT_NEAR(back.mount.max_range, 12.0, 1e-6);
  EXPECT_NEAR(back.mount.rate_hz, 20.0, 1e-4);
  EXPECT_NEAR(back.angle_min, s.angle_min, 1e-6);
  EXPECT_NEAR(back.angle_increment, s.angle_increment, 1e-6);
  ASSERT_EQ(back.ranges.size(), 5u);
  EXPECT_TRUE(std::isinf(back.ranges[1]) && back.ranges[1] > 0);
  EXPECT_TRUE(std::isinf(back.ranges[2]) && back.ranges[2] < 0);
}

TEST(RosConversions, FullCircleScanKeepsItsFieldOfView) {
  SensorMount m = frontMount();
  m.fov = 2.0 * M_PI;
  m.beams = 360;
  Scan s;
  s.mount = m;
  s.angle_min = m.angleMin();
  s.angle_increment = m.angleIncrement();
  s.ranges.assign(360, 2.0f);
  const sensor_msgs::LaserScan msg = toLaserScan(s, ros::Time(1.0));
  EXPECT_NEAR(msg.angle_max - msg.angle_min, 2.0 * M_PI * 359.0 / 360.0, 1e-5);
  const Scan back = fromLaserScan(msg, m);
  EXPECT_TRUE(back.mount.fullCircle());
  EXPECT_NEAR(back.mount.angleIncrement(), m.angleIncrement(), 1e-6);
}

TEST(RosConversions, RejectsBadInput) {
  EXPECT_THROW(toRosTime(-1.0), std::invalid_argument);
  EXPECT_THROW(toRosTime(std::nan("")), std::invalid_argument);
  EXPECT_EQ(toRosTime(1000.25), ros::Time(1000.25));
  sensor_msgs::LaserScan empty;
  EXPECT_THROW(fromLaserScan(empty, frontMount()), std::invalid_argument);
}

TEST(RosConversions, OccupancyGridRoundTrips) {
  OccupancyGrid g(3, 2, 0.1, -0.5, 1.5);
  g.set(0, 0, OccupancyGrid::kOccupied);
  g.set(2, 1, OccupancyGrid::kFree);
  g.set(1, 1, 42);
  const nav_msgs::OccupancyGrid msg = toOccupancyGridMsg(g, ros::Time(12.5), "map");
  EXPECT_EQ(msg.header.frame_id, "map");
  EXPECT_EQ(msg.header.stamp, ros::Time(12.5));
  EXPECT_EQ(msg.info.width, 3u);
  EXPECT_EQ(msg.info.height, 2u);
  EXPECT_FLOAT_EQ(msg.info.resolution, 0.1f);
  EXPECT_DOUBLE_EQ(msg.info.origin.position.x, -0.5);
  EXPECT_DOUBLE_EQ(msg.info.origin.position.y, 1.5);
  EXPECT_DOUBLE_EQ(msg.info.origin.orientation.w, 1.0);
  EXPECT_EQ(msg.data[0], 100);  // row-major from the lowest y, as nav_msgs
  EXPECT_EQ(msg.data[5], 0);
  const OccupancyGrid back = fromOccupancyGridMsg(msg);
  EXPECT_EQ(back.cells(), g.cells());
  EXPECT_NEAR(back.resolution(), 0.1, 1e-7);
  EXPECT_DOUBLE_EQ(back.originY(), 1.5);

  nav_msgs::OccupancyGrid bad = msg;
  bad.data.pop_back();
  EXPECT_THROW(fromOccupancyGridMsg(bad), std::invalid_argument);
  bad = msg;
  bad.info.origin.orientation = yawToQuaternion(0.3);
  EXPECT_THROW(fromOccupancyGridMsg(bad), std::invalid_argument);
}

TEST(RosConversions, PathKeepsEveryPoseAndStamp) {
  const std::vector<StampedPose> poses = {{1000.0, {0.0, 0.0, 0.0}}, {1000.5, {1.0, -2.0, 1.5}}};
  const nav_msgs::Path path = toPath(poses, ros::Time(1001.0), "map");
  EXPECT_EQ(path.header.frame_id, "map");
  ASSERT_EQ(path.poses.size(), 2u);
  EXPECT_EQ(path.poses[1].header.stamp, ros::Time(1000.5));
  EXPECT_EQ(path.poses[1].header.frame_id, "map");
  EXPECT_DOUBLE_EQ(path.poses[1].pose.position.y, -2.0);
  EXPECT_NEAR(quaternionToYaw(path.poses[1].pose.orientation), 1.5, 1e-12);
  const geometry_msgs::PoseStamped p = toPoseStamped({3.0, 4.0, -0.5}, ros::Time(7.0), "odom");
  EXPECT_EQ(p.header.frame_id, "odom");
  EXPECT_DOUBLE_EQ(p.pose.position.x, 3.0);
}
