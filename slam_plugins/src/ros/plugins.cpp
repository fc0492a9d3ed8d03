// The backends as pluginlib plugins of type slam_plugins::SlamBackend (see
// plugins.xml). Each backend adds its include and one export line.
#include <pluginlib/class_list_macros.hpp>

#include "slam_plugins/likelihood_field_slam.h"

PLUGINLIB_EXPORT_CLASS(slam_plugins::LikelihoodFieldSlam, slam_plugins::SlamBackend)
