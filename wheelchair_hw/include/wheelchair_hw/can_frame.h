#pragma once

#include <array>
#include <cstdint>

namespace wheelchair_hw {

// One classic CAN frame (up to 8 data bytes), independent of the transport.
struct CanFrame {
  uint32_t id = 0;         // 11-bit standard or 29-bit extended identifier
  bool extended = false;   // 29-bit identifier
  bool rtr = false;        // remote transmission request (no data)
  bool error = false;      // SocketCAN error frame (id holds the error class)
  uint8_t dlc = 0;         // data length 0..8
  std::array<uint8_t, 8> data{};
  // Received frames: arrival time (s) on the receiving transport's clock, the
  // kernel's or the adapter's stamp where there is one; 0 when unknown. Not
  // part of the frame's identity (operator== ignores it).
  double stamp = 0.0;

  static constexpr uint32_t kMaxStandardId = 0x7FF;
  static constexpr uint32_t kMaxExtendedId = 0x1FFFFFFF;

  bool operator==(const CanFrame& o) const {
    if (id != o.id || extended != o.extended || rtr != o.rtr || error != o.error || dlc != o.dlc) {
      return false;
    }
    if (rtr) return true;
    for (int i = 0; i < dlc && i < 8; ++i) {
      if (data[i] != o.data[i]) return false;
    }
    return true;
  }
  bool operator!=(const CanFrame& o) const { return !(*this == o); }
};

}  // namespace wheelchair_hw
