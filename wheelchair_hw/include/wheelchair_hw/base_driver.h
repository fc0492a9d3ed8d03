#pragma once

#include "wheelchair_hw/wheel_state.h"

namespace wheelchair_hw {

// The drive base behind one interface: encoder state in, wheel commands out.
class BaseDriver {
 public:
  virtual ~BaseDriver() = default;
  virtual bool open() = 0;
  virtual void close() = 0;
  // Latest encoder state; false when nothing new arrived within timeout_s.
  virtual bool read(WheelState& state, double timeout_s) = 0;
  virtual bool write(const WheelCommand& command) = 0;
};

}  // namespace wheelchair_hw
