// The backends as pluginlib plugins of type slam_plugins::SlamBackend (see
// plugins.xml). Each backend adds its include and one export line.
#include <pluginlib/class_list_macros.hpp>

#include "slam_plugins/graph_slam.h"
#include "slam_plugins/likelihood_field_slam.h"
#include "slam_plugins/mrpt_icp_slam.h"
#include "slam_plugins/mrpt_rbpf_slam.h"
#include "slam_plugins/particle_filter_slam.h"

PLUGINLIB_EXPORT_CLASS(slam_plugins::LikelihoodFieldSlam, slam_plugins::SlamBackend)
PLUGINLIB_EXPORT_CLASS(slam_plugins::GraphSlam, slam_plugins::SlamBackend)
PLUGINLIB_EXPORT_CLASS(slam_plugins::ParticleFilterSlam, slam_plugins::SlamBackend)
PLUGINLIB_EXPORT_CLASS(slam_plugins::MrptIcpSlam, slam_plugins::SlamBackend)
PLUGINLIB_EXPORT_CLASS(slam_plugins::MrptRbpfSlam, slam_plugins::SlamBackend)
