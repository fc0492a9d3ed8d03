#pragma once

namespace slam_plugins {

// The registry hook of slam_mrpt: slam_core (BackendRegistry) must not link
// MRPT, so it only knows the names "mrpt_icp" and "mrpt_rbpf" (configurations
// naming them are valid everywhere). ROS-free code that links slam_mrpt calls
// registerAll() once before BackendRegistry::create("mrpt_icp"), or
// constructs MrptIcpSlam / MrptRbpfSlam directly. pluginlib needs neither.
class MrptBackends {
 public:
  // Adds mrpt_icp and mrpt_rbpf to BackendRegistry; idempotent, thread-safe.
  static void registerAll();
};

}  // namespace slam_plugins
