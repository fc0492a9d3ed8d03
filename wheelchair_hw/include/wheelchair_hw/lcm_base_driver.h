#pragma once

#include <memory>

#include "wheelchair_hw/base_driver.h"
#include "wheelchair_hw/can_clock.h"
#include "wheelchair_hw/lcm_traffic.h"

namespace wheelchair_hw {

// A BaseDriver decorator that publishes every wheel command written on
// LcmTraffic's HW_MOTOR_CMD channel (whichever backend is behind it).
class LcmBaseDriver : public BaseDriver {
 public:
  // `traffic` must outlive this.
  LcmBaseDriver(std::unique_ptr<BaseDriver> inner, LcmTraffic& traffic, CanClock clock = {});

  bool open() override { return inner_->open(); }
  void close() override { inner_->close(); }
  bool read(WheelState& state, double timeout_s) override { return inner_->read(state, timeout_s); }
  bool write(const WheelCommand& command) override;

  BaseDriver& inner() { return *inner_; }

 private:
  std::unique_ptr<BaseDriver> inner_;
  LcmTraffic& traffic_;
  CanClock clock_;
};

}  // namespace wheelchair_hw
