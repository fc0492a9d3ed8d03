#pragma once

#include <memory>
#include <string>

#include "wheelchair_hw/can_clock.h"
#include "wheelchair_hw/can_transport.h"
#include "wheelchair_hw/lcm_traffic.h"

namespace wheelchair_hw {

// A CanTransport decorator that publishes every frame received (rx, error
// frames included) and sent (tx) on LcmTraffic's HW_CAN_<bus> channel, and
// otherwise passes everything through. Wrap the transport handed to a
// CanBaseDriver to record a drive without touching the driver:
//
//   CanBaseDriver base(std::make_unique<LcmCanTransport>(std::move(socket), traffic, "can0"), map);
class LcmCanTransport : public CanTransport {
 public:
  // `traffic` must outlive this; `clock` stamps the frames (default: the
  // steady clock, as CanBaseDriver stamps its WheelStates).
  LcmCanTransport(std::unique_ptr<CanTransport> inner, LcmTraffic& traffic, std::string bus,
                  CanClock clock = {});

  void open() override { inner_->open(); }
  void close() override { inner_->close(); }
  bool isOpen() const override { return inner_->isOpen(); }
  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame, double timeout_s) override;
  CanErrorState errorState() const override { return inner_->errorState(); }

  CanTransport& inner() { return *inner_; }

 private:
  double now() const { return clock_ ? clock_() : steadySeconds(); }

  std::unique_ptr<CanTransport> inner_;
  LcmTraffic& traffic_;
  std::string bus_;
  CanClock clock_;
};

}  // namespace wheelchair_hw
