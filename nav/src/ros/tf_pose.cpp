#include "tf_pose.h"

#include "wheelchair_hw/ros_conversions.h"

namespace wheelchair_nav {

bool lookupPose2D(const tf2_ros::Buffer& tf, const std::string& frame, const std::string& child,
                  wheelchair_hw::Pose2D& pose, double& stamp) {
  try {
    const geometry_msgs::TransformStamped t = tf.lookupTransform(frame, child, ros::Time(0));
    pose = wheelchair_hw::fromTransformMsg(t.transform);
    stamp = t.header.stamp.toSec();
    return true;
  } catch (const tf2::TransformException&) {
    return false;
  }
}

}  // namespace wheelchair_nav
