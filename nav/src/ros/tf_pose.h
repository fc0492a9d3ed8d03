#pragma once

#include <tf2_ros/buffer.h>

#include <string>

#include "wheelchair_hw/pose2d.h"

namespace wheelchair_nav {

// The newest pose of `child` in `frame` on tf, with its stamp (s); false when
// tf does not have it.
bool lookupPose2D(const tf2_ros::Buffer& tf, const std::string& frame, const std::string& child,
                  wheelchair_hw::Pose2D& pose, double& stamp);

}  // namespace wheelchair_nav
