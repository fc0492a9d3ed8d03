#pragma once

#include "wheelchair_hw/can_error_state.h"
#include "wheelchair_hw/can_frame.h"

namespace wheelchair_hw {

// Frame I/O on one CAN bus: SocketCAN, SLCAN, or a fake in tests.
class CanTransport {
 public:
  virtual ~CanTransport() = default;
  // Opens the bus; throws std::runtime_error with the reason on failure.
  virtual void open() = 0;
  virtual void close() = 0;
  virtual bool isOpen() const = 0;
  // Queues one frame; false when it could not be sent (bus-off, full, closed).
  virtual bool send(const CanFrame& frame) = 0;
  // Waits up to timeout_s for one data frame; false on timeout or when closed.
  virtual bool receive(CanFrame& frame, double timeout_s) = 0;
  virtual CanErrorState errorState() const = 0;
};

}  // namespace wheelchair_hw
