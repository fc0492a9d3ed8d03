#include "wheelchair_sim/sim_lidar_driver.h"

#include <stdexcept>
#include <utility>

namespace wheelchair_sim {

SimLidarDriver::SimLidarDriver(std::shared_ptr<LiveSimulation> simulation, std::size_t sensor)
    : simulation_(std::move(simulation)), sensor_(sensor) {
  if (!simulation_ || sensor_ >= simulation_->sensorCount()) throw std::out_of_range("SimLidarDriver: no such sensor");
}

bool SimLidarDriver::start() {
  started_ = true;
  return true;
}

bool SimLidarDriver::nextRevolution(wheelchair_hw::Scan& scan, double timeout_s) {
  if (!started_) return false;
  return simulation_->nextScan(sensor_, scan, timeout_s);
}

wheelchair_hw::LidarInfo SimLidarDriver::info() {
  wheelchair_hw::LidarInfo i;
  i.model = "simulated";
  i.firmware = "wheelchair_sim";
  i.hardware = "-";
  i.serial_number = simulation_->mount(sensor_).name;
  return i;
}

}  // namespace wheelchair_sim
