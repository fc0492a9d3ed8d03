#pragma once

#include <cstddef>
#include <memory>

#include "wheelchair_hw/lidar_driver.h"
#include "wheelchair_sim/live_simulation.h"

namespace wheelchair_sim {

// One simulated LiDAR of a LiveSimulation behind the HAL's LidarDriver.
class SimLidarDriver : public wheelchair_hw::LidarDriver {
 public:
  SimLidarDriver(std::shared_ptr<LiveSimulation> simulation, std::size_t sensor);

  bool open() override { return true; }
  bool start() override;
  void stop() override { started_ = false; }
  bool nextRevolution(wheelchair_hw::Scan& scan, double timeout_s) override;
  wheelchair_hw::LidarHealth health() override { return {}; }
  wheelchair_hw::LidarInfo info() override;

 private:
  std::shared_ptr<LiveSimulation> simulation_;
  std::size_t sensor_;
  bool started_ = false;
};

}  // namespace wheelchair_sim
