#include "wheelchair_hw/lcm_base_driver.h"

namespace wheelchair_hw {

LcmBaseDriver::LcmBaseDriver(std::unique_ptr<BaseDriver> inner, LcmTraffic& traffic, CanClock clock)
    : inner_(std::move(inner)), traffic_(traffic), clock_(std::move(clock)) {}

bool LcmBaseDriver::write(const WheelCommand& command) {
  traffic_.publishMotorCommand(clock_ ? clock_() : steadySeconds(), command);
  return inner_->write(command);
}

}  // namespace wheelchair_hw
