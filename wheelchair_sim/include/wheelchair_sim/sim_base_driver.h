#pragma once

#include <memory>

#include "wheelchair_hw/base_driver.h"
#include "wheelchair_sim/live_simulation.h"

namespace wheelchair_sim {

// The simulated drive base of a LiveSimulation behind the HAL's BaseDriver:
// encoder ticks out, wheel velocity commands in (turned back into a body
// velocity with the chair model's wheel geometry).
class SimBaseDriver : public wheelchair_hw::BaseDriver {
 public:
  explicit SimBaseDriver(std::shared_ptr<LiveSimulation> simulation);

  bool open() override { return true; }
  void close() override;
  bool read(wheelchair_hw::WheelState& state, double timeout_s) override;
  bool write(const wheelchair_hw::WheelCommand& command) override;

 private:
  std::shared_ptr<LiveSimulation> simulation_;
};

}  // namespace wheelchair_sim
