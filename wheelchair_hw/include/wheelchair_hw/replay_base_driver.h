#pragma once

#include <memory>
#include <string>

#include "wheelchair_hw/base_driver.h"
#include "wheelchair_hw/can_base_driver.h"
#include "wheelchair_hw/replay_can_transport.h"
#include "wheelchair_hw/signal_map.h"

namespace wheelchair_hw {

// The `replay` base backend: the CAN frames recorded in an LCM log go through
// the same SignalMap and CanBaseDriver decoding as on the live bus, stamped
// with their recorded times, so the WheelState sequence of a real drive
// re-runs offline. Commands written are counted and dropped.
class ReplayBaseDriver : public BaseDriver {
 public:
  struct Options {
    std::string log_path;
    std::string channel = "HW_CAN_can0";
    bool realtime = false;  // false: as fast as possible
    double speed = 1.0;     // with realtime
    CanBaseDriver::Options driver;  // signal names (its clock is replaced)
  };

  ReplayBaseDriver(SignalMap map, Options options);

  // False with lastError() (naming the file) when the log cannot be opened
  // or a required signal is missing.
  bool open() override;
  void close() override;
  // As CanBaseDriver::read; timeout_s must be > 0 (it bounds the wait even
  // when replaying as fast as possible). False at the end of the log and on a
  // bad log (lastError() names the file and the byte offset).
  bool read(WheelState& state, double timeout_s) override;
  bool write(const WheelCommand& command) override;

  bool finished() const { return transport_->finished(); }
  std::string lastError() const;
  const ReplayCanTransport& transport() const { return *transport_; }

 private:
  ReplayCanTransport* transport_;  // owned by driver_
  std::unique_ptr<CanBaseDriver> driver_;
};

}  // namespace wheelchair_hw
