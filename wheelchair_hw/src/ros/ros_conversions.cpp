#include "wheelchair_hw/ros_conversions.h"

#include "wheelchair_hw/urdf_writer.h"

#include <cmath>
#include <stdexcept>

namespace wheelchair_hw {

ros::Time toRosTime(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0 || seconds > 4294967295.0) {
    throw std::invalid_argument("time " + std::to_string(seconds) + " s is not representable as ros::Time");
  }
  return ros::Time(seconds);
}

geometry_msgs::Quaternion yawToQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  const double half = 0.5 * yaw;
  q.x = 0.0;
  q.y = 0.0;
  q.z = std::sin(half);
  q.w = std::cos(half);
  return q;
}

double quaternionToYaw(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

geometry_msgs::Pose toPoseMsg(const Pose2D& pose, double z) {
  geometry_msgs::Pose p;
  p.position.x = pose.x;
  p.position.y = pose.y;
  p.position.z = z;
  p.orientation = yawToQuaternion(pose.theta);
  return p;
}

Pose2D fromPoseMsg(const geometry_msgs::Pose& pose) {
  return {pose.position.x, pose.position.y, normalizeAngle(quaternionToYaw(pose.orientation))};
}

geometry_msgs::Transform toTransformMsg(const Pose2D& pose, double z) {
  geometry_msgs::Transform t;
  t.translation.x = pose.x;
  t.translation.y = pose.y;
  t.translation.z = z;
  t.rotation = yawToQuaternion(pose.theta);
  return t;
}

Pose2D fromTransformMsg(const geometry_msgs::Transform& transform) {
  return {transform.translation.x, transform.translation.y, normalizeAngle(quaternionToYaw(transform.rotation))};
}

SensorMount mountFromTransformMsg(const geometry_msgs::Transform& transform, const std::string& name) {
  const Pose2D p = fromTransformMsg(transform);
  SensorMount mount;
  mount.name = name;
  mount.x = p.x;
  mount.y = p.y;
  mount.yaw = p.theta;
  mount.z = transform.translation.z;
  return mount;
}

geometry_msgs::TransformStamped toTransformStamped(const Pose2D& pose, const ros::Time& stamp,
                                                   const std::string& parent_frame,
                                                   const std::string& child_frame) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent_frame;
  t.child_frame_id = child_frame;
  t.transform = toTransformMsg(pose);
  return t;
}

geometry_msgs::TransformStamped mountTransform(const SensorMount& mount, const ros::Time& stamp,
                                               const std::string& base_frame) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = base_frame;
  t.child_frame_id = mount.frameId();
  t.transform = toTransformMsg(mount.pose(), mount.z);
  return t;
}

std::vector<geometry_msgs::TransformStamped> wheelTransforms(double wheel_separation, double wheel_diameter,
                                                             const ros::Time& stamp, const std::string& base_frame) {
  std::vector<geometry_msgs::TransformStamped> out;
  for (int side = 0; side < 2; ++side) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = stamp;
    t.header.frame_id = base_frame;
    t.child_frame_id = UrdfWriter::wheelLink(side);
    geometry_msgs::Vector3& at = t.transform.translation;
    UrdfWriter::wheelOrigin(wheel_separation, wheel_diameter, side, at.x, at.y, at.z);
    t.transform.rotation.w = 1.0;
    out.push_back(t);
  }
  return out;
}

nav_msgs::Odometry toOdometry(const Pose2D& pose, const VelocityCommand& velocity, const ros::Time& stamp,
                              const std::string& frame, const std::string& child_frame,
                              const OdometryVariances& variances) {
  nav_msgs::Odometry odom;
  odom.header.stamp = stamp;
  odom.header.frame_id = frame;
  odom.child_frame_id = child_frame;
  odom.pose.pose = toPoseMsg(pose);
  odom.twist.twist.linear.x = velocity.linear;
  odom.twist.twist.angular.z = velocity.angular;
  // Row-major 6 x 6 over (x, y, z, roll, pitch, yaw).
  odom.pose.covariance[0] = variances.x;
  odom.pose.covariance[7] = variances.y;
  odom.pose.covariance[35] = variances.yaw;
  odom.twist.covariance[0] = variances.linear;
  odom.twist.covariance[35] = variances.angular;
  return odom;
}

void toLaserScan(const Scan& scan, const ros::Time& stamp, sensor_msgs::LaserScan& out) {
  out.header.stamp = stamp;
  out.header.frame_id = scan.mount.frameId();
  out.angle_min = static_cast<float>(scan.angle_min);
  const std::size_t n = scan.ranges.size();
  out.angle_max = static_cast<float>(scan.angle_min + (n > 0 ? static_cast<double>(n - 1) : 0.0) * scan.angle_increment);
  out.angle_increment = static_cast<float>(scan.angle_increment);
  out.time_increment = 0.0f;
  out.scan_time = static_cast<float>(scan.scan_time);
  out.range_min = static_cast<float>(scan.mount.min_range);
  out.range_max = static_cast<float>(scan.mount.max_range);
  out.ranges = scan.ranges;
  out.intensities.clear();
}

sensor_msgs::LaserScan toLaserScan(const Scan& scan, const ros::Time& stamp) {
  sensor_msgs::LaserScan out;
  toLaserScan(scan, stamp, out);
  return out;
}

Scan fromLaserScan(const sensor_msgs::LaserScan& msg, const SensorMount& mount) {
  if (msg.ranges.empty()) throw std::invalid_argument("LaserScan in '" + msg.header.frame_id + "' has no ranges");
  if (!std::isfinite(msg.angle_min) || !std::isfinite(msg.angle_increment)) {
    throw std::invalid_argument("LaserScan in '" + msg.header.frame_id + "' has non-finite angles");
  }
  Scan scan;
  scan.stamp = msg.header.stamp.toSec();
  scan.angle_min = msg.angle_min;
  scan.angle_increment = msg.angle_increment;
  scan.scan_time = msg.scan_time;
  scan.ranges = msg.ranges;
  scan.mount = mount;
  scan.mount.min_range = msg.range_min;
  scan.mount.max_range = msg.range_max;
  scan.mount.beams = static_cast<int>(msg.ranges.size());
  const double n = static_cast<double>(msg.ranges.size());
  const double span = std::fabs(msg.angle_increment) * n;
  // A full circle does not repeat its first beam (SensorMount's convention).
  scan.mount.fov = std::fabs(span - 2.0 * M_PI) < 0.5 * std::fabs(msg.angle_increment) + 1e-6
                       ? 2.0 * M_PI
                       : std::fabs(msg.angle_increment) * (n - 1.0);
  if (msg.scan_time > 0.0f) scan.mount.rate_hz = 1.0 / msg.scan_time;
  return scan;
}

nav_msgs::OccupancyGrid toOccupancyGridMsg(const OccupancyGrid& grid, const ros::Time& stamp,
                                           const std::string& frame) {
  nav_msgs::OccupancyGrid msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = frame;
  msg.info.map_load_time = stamp;
  msg.info.resolution = static_cast<float>(grid.resolution());
  msg.info.width = static_cast<uint32_t>(grid.width());
  msg.info.height = static_cast<uint32_t>(grid.height());
  msg.info.origin = toPoseMsg(Pose2D(grid.originX(), grid.originY(), 0.0));
  msg.data = grid.cells();
  return msg;
}

OccupancyGrid fromOccupancyGridMsg(const nav_msgs::OccupancyGrid& msg) {
  const std::size_t w = msg.info.width, h = msg.info.height;
  if (msg.data.size() != w * h) {
    throw std::invalid_argument("OccupancyGrid of " + std::to_string(w) + " x " + std::to_string(h) + " cells has " +
                                std::to_string(msg.data.size()) + " values");
  }
  if (!(msg.info.resolution > 0.0f)) throw std::invalid_argument("OccupancyGrid resolution must be > 0");
  if (std::fabs(quaternionToYaw(msg.info.origin.orientation)) > 1e-6) {
    throw std::invalid_argument("OccupancyGrid with a rotated origin is not supported");
  }
  OccupancyGrid grid(static_cast<int>(w), static_cast<int>(h), msg.info.resolution, msg.info.origin.position.x,
                     msg.info.origin.position.y);
  grid.cells() = msg.data;
  return grid;
}

geometry_msgs::PoseStamped toPoseStamped(const Pose2D& pose, const ros::Time& stamp, const std::string& frame) {
  geometry_msgs::PoseStamped msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = frame;
  msg.pose = toPoseMsg(pose);
  return msg;
}

nav_msgs::Path toPath(const std::vector<StampedPose>& poses, const ros::Time& stamp, const std::string& frame) {
  nav_msgs::Path path;
  path.header.stamp = stamp;
  path.header.frame_id = frame;
  path.poses.reserve(poses.size());
  for (const StampedPose& p : poses) path.poses.push_back(toPoseStamped(p.pose, toRosTime(p.stamp), frame));
  return path;
}

}  // namespace wheelchair_hw
