#pragma once

#include <memory>

#include "wheelchair_hw/driver_backend.h"
#include "wheelchair_sim/live_simulation.h"

namespace wheelchair_sim {

// The Hw nodelet's `sim` backend (pluginlib name wheelchair_sim/SimBackend):
// one LiveSimulation under the base and every LiDAR, in real time.
// Parameters (Settings::parameters, all optional):
//   world        world name or file (default small_room)
//   noise        odometry noise: thesis (default) | probabilistic | none
//   seed         default 1
//   x, y, yaw    start pose in the world (default: the world's start)
//   tick         simulation step, s (default 0.01)
//   range_noise  std of the simulated ranges, m (default 0.03)
class SimDriverBackend : public wheelchair_hw::DriverBackend {
 public:
  void configure(const Settings& settings) override;
  std::unique_ptr<wheelchair_hw::LidarDriver> makeLidar(std::size_t index) override;
  std::unique_ptr<wheelchair_hw::BaseDriver> makeBase() override;

  // Null before configure().
  const std::shared_ptr<LiveSimulation>& simulation() const { return simulation_; }

 private:
  std::shared_ptr<LiveSimulation> simulation_;
};

}  // namespace wheelchair_sim
