#include "wheelchair_hw/can_error_state.h"

#include <linux/can.h>
#include <linux/can/error.h>

#include <string>

namespace wheelchair_hw {

const char* toString(CanBusState state) {
  switch (state) {
    case CanBusState::kClosed: return "closed";
    case CanBusState::kErrorActive: return "error-active";
    case CanBusState::kErrorWarning: return "error-warning";
    case CanBusState::kErrorPassive: return "error-passive";
    case CanBusState::kBusOff: return "bus-off";
  }
  return "unknown";
}

void CanErrorState::apply(const CanFrame& f, double now) {
  ++error_frames;
  const uint32_t cls = f.id & CAN_ERR_MASK;
  const uint8_t* d = f.data.data();
  std::string words;
  auto add = [&words](const char* w) { words += (words.empty() ? "" : ", ") + std::string(w); };

  if (cls & CAN_ERR_TX_TIMEOUT) add("TX timeout");
  if (cls & CAN_ERR_LOSTARB) add("lost arbitration");
  if (cls & CAN_ERR_CRTL) {
    const uint8_t c = d[1];
    if (c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) {
      ++rx_overflows;
      add("controller buffer overflow");
    }
    if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
      if (bus != CanBusState::kBusOff) bus = CanBusState::kErrorPassive;
      add("error-passive");
    } else if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
      if (bus != CanBusState::kBusOff) bus = CanBusState::kErrorWarning;
      add("error-warning");
    }
    if (c & CAN_ERR_CRTL_ACTIVE) {
      if (bus != CanBusState::kBusOff) bus = CanBusState::kErrorActive;
      add("back to error-active");
    }
  }
  if (cls & CAN_ERR_PROT) {
    ++protocol_errors;
    add("protocol violation");
  }
  if (cls & CAN_ERR_TRX) add("transceiver error");
  if (cls & CAN_ERR_ACK) {
    ++protocol_errors;
    add("no ACK on transmission");
  }
  if (cls & CAN_ERR_BUSERROR) {
    ++protocol_errors;
    add("bus error");
  }
  if (cls & CAN_ERR_BUSOFF) {
    if (bus != CanBusState::kBusOff) {
      ++bus_off_count;
      bus_off_since = now;
    }
    bus = CanBusState::kBusOff;
    add("bus-off");
  }
  if (cls & CAN_ERR_RESTARTED) {
    if (bus == CanBusState::kBusOff) ++recoveries;
    bus = CanBusState::kErrorActive;
    add("controller restarted");
  }
  if (words.empty()) words = "unclassified error frame";
  last_error = words;
}

}  // namespace wheelchair_hw
