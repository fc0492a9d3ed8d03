#pragma once

#include <cstdint>
#include <string>

#include "wheelchair_hw/can_frame.h"

namespace wheelchair_hw {

// The controller's fault confinement state (ISO 11898).
enum class CanBusState { kClosed, kErrorActive, kErrorWarning, kErrorPassive, kBusOff };

const char* toString(CanBusState state);

// What a transport knows about bus health: the state, counters and the last
// error in words. SocketCAN error frames are decoded by apply().
struct CanErrorState {
  CanBusState bus = CanBusState::kClosed;
  uint64_t error_frames = 0;     // error frames received
  uint64_t bus_off_count = 0;    // times the controller went bus-off
  uint64_t recoveries = 0;       // times it came back from bus-off
  uint64_t rx_overflows = 0;     // controller or transport receive overflows
  uint64_t tx_errors = 0;        // frames the transport failed to send (or NACKed)
  uint64_t protocol_errors = 0;  // bus protocol errors (stuff, form, ack, ...)
  uint64_t malformed = 0;        // records or lines that could not be decoded
  double bus_off_since = 0.0;    // clock time of the last bus-off
  std::string last_error;        // the last error in words, empty if none

  // Decodes one SocketCAN error frame (linux/can/error.h layout) at time `now`.
  void apply(const CanFrame& error_frame, double now);
  bool busOff() const { return bus == CanBusState::kBusOff; }
};

}  // namespace wheelchair_hw
