#pragma once

// The one place where the project's plain types meet ROS messages. Nothing
// else converts: nodelets and tools call these functions.
//
// Conventions: REP-103 (SI units, counter-clockwise angles), REP-105 frames
// (odom -> base_link -> one frame per LiDAR mount, named mount.frameId()),
// REP-117 ranges (+inf: no return within max range, -inf: too close to
// measure, NaN: erroneous reading; all kept as they are).

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/time.h>
#include <sensor_msgs/LaserScan.h>

#include <string>
#include <vector>

#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/scan.h"
#include "wheelchair_hw/sensor_mount.h"
#include "wheelchair_hw/stamped_pose.h"
#include "wheelchair_hw/velocity_command.h"

namespace wheelchair_hw {

// The base frame every mount hangs from.
inline const char* baseFrameId() { return "base_link"; }

// Seconds (simulated or wall) as a ros::Time; negative or non-finite times
// are a std::invalid_argument (ros::Time cannot hold them).
ros::Time toRosTime(double seconds);

// A rotation about z by `yaw`, and back (the yaw of any quaternion: its
// rotation projected onto the plane).
geometry_msgs::Quaternion yawToQuaternion(double yaw);
double quaternionToYaw(const geometry_msgs::Quaternion& q);

// A planar pose at z = 0 (or `z`), and back (z and roll/pitch dropped).
geometry_msgs::Pose toPoseMsg(const Pose2D& pose, double z = 0.0);
Pose2D fromPoseMsg(const geometry_msgs::Pose& pose);
geometry_msgs::Transform toTransformMsg(const Pose2D& pose, double z = 0.0);
Pose2D fromTransformMsg(const geometry_msgs::Transform& transform);
geometry_msgs::TransformStamped toTransformStamped(const Pose2D& pose, const ros::Time& stamp,
                                                   const std::string& parent_frame,
                                                   const std::string& child_frame);

// The fixed transform base_link -> mount.frameId(), including the mount height.
geometry_msgs::TransformStamped mountTransform(const SensorMount& mount, const ros::Time& stamp,
                                               const std::string& base_frame = baseFrameId());
// The other way: a mount named `name` at a base frame -> LiDAR frame transform
// (x, y, yaw and z; the other fields keep SensorMount's defaults).
SensorMount mountFromTransformMsg(const geometry_msgs::Transform& transform, const std::string& name);

// The fixed transforms base_link -> the two wheel links of the URDF (UrdfWriter), at rest
// (no joint states: rviz's robot model needs every link in tf).
std::vector<geometry_msgs::TransformStamped> wheelTransforms(double wheel_separation, double wheel_diameter,
                                                             const ros::Time& stamp,
                                                             const std::string& base_frame = baseFrameId());

// nav_msgs/Odometry: the pose of `child_frame` in `frame` and the body
// velocity in `child_frame` (as REP-105 and nav_msgs say). Covariances are
// left zero (unknown) unless given as the diagonal variances.
struct OdometryVariances {
  double x = 0.0, y = 0.0, yaw = 0.0;       // pose
  double linear = 0.0, angular = 0.0;       // twist
};
nav_msgs::Odometry toOdometry(const Pose2D& pose, const VelocityCommand& velocity, const ros::Time& stamp,
                              const std::string& frame, const std::string& child_frame,
                              const OdometryVariances& variances = OdometryVariances());

// A scan as sensor_msgs/LaserScan in frame mount.frameId(): angles from the
// scan, range limits from the mount, ranges copied unchanged (no
// intensities). The beams of a simulated scan are simultaneous, so
// time_increment is zero.
void toLaserScan(const Scan& scan, const ros::Time& stamp, sensor_msgs::LaserScan& out);
sensor_msgs::LaserScan toLaserScan(const Scan& scan, const ros::Time& stamp);

// A LaserScan as a Scan seen by `mount` (its pose comes from tf or the
// sensor configuration, which the message does not carry). Range limits,
// beam count and field of view are taken from the message; the mount's
// name, pose, rate and noise are kept. Throws std::invalid_argument when the
// message is inconsistent (no beams, non-finite angles).
Scan fromLaserScan(const sensor_msgs::LaserScan& msg, const SensorMount& mount);

// nav_msgs/OccupancyGrid with the same cells (both use nav_msgs
// conventions), the origin unrotated at z = 0; and back. fromOccupancyGridMsg
// throws std::invalid_argument when the data size does not match, the
// resolution is not > 0 or the origin is rotated.
nav_msgs::OccupancyGrid toOccupancyGridMsg(const OccupancyGrid& grid, const ros::Time& stamp,
                                           const std::string& frame);
OccupancyGrid fromOccupancyGridMsg(const nav_msgs::OccupancyGrid& msg);

geometry_msgs::PoseStamped toPoseStamped(const Pose2D& pose, const ros::Time& stamp, const std::string& frame);
// A trajectory as nav_msgs/Path in `frame`, each pose at its own stamp
// (stamp = the path's when it is empty). Stamps that ros::Time cannot hold
// are a std::invalid_argument, as in toRosTime.
nav_msgs::Path toPath(const std::vector<StampedPose>& poses, const ros::Time& stamp, const std::string& frame);

}  // namespace wheelchair_hw
