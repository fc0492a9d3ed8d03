#include "wheelchair_sim/sim_base_driver.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace wheelchair_sim {

SimBaseDriver::SimBaseDriver(std::shared_ptr<LiveSimulation> simulation) : simulation_(std::move(simulation)) {
  if (!simulation_) throw std::invalid_argument("SimBaseDriver: no simulation");
}

void SimBaseDriver::close() { simulation_->command({}); }

bool SimBaseDriver::read(wheelchair_hw::WheelState& state, double timeout_s) {
  return simulation_->nextWheelState(state, timeout_s);
}

bool SimBaseDriver::write(const wheelchair_hw::WheelCommand& command) {
  const wheelchair_hw::WheelchairModel& m = simulation_->model();
  const double radius = 0.5 * m.wheel_diameter;
  wheelchair_hw::VelocityCommand v;
  v.linear = radius * 0.5 * (command.left_velocity + command.right_velocity);
  v.angular = radius * (command.right_velocity - command.left_velocity) / m.wheel_separation;
  if (!std::isfinite(v.linear) || !std::isfinite(v.angular)) v = {};
  simulation_->command(v);
  return true;
}

}  // namespace wheelchair_sim
