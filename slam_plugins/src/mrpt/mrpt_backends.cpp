#include "slam_plugins/mrpt_backends.h"

#include <memory>

#include "slam_plugins/backend_registry.h"
#include "slam_plugins/mrpt_icp_slam.h"
#include "slam_plugins/mrpt_rbpf_slam.h"

namespace slam_plugins {

void MrptBackends::registerAll() {
  BackendRegistry::add("mrpt_icp", [] { return std::unique_ptr<SlamBackend>(new MrptIcpSlam()); });
  BackendRegistry::add("mrpt_rbpf", [] { return std::unique_ptr<SlamBackend>(new MrptRbpfSlam()); });
}

}  // namespace slam_plugins
