#pragma once

#include <cstdint>
#include <string>

#include "wheelchair_hw/can_frame.h"

namespace wheelchair_hw {

// One signal of a CAN frame, as a DBC file would describe it. The field covers
// bytes [byte, byte + byteCount()) of the payload; those bytes are read as one
// integer (little-endian: first byte least significant; big-endian: first byte
// most significant) and the signal is `bits` bits of it from bit `bit` (0 = the
// least significant bit). physical = raw * scale + offset.
struct CanSignal {
  std::string name;
  uint32_t id = 0;
  bool extended = false;
  int byte = 0;  // first payload byte
  int bit = 0;   // shift inside the assembled integer (0..7)
  int bits = 8;  // width 1..64
  bool big_endian = false;
  bool is_signed = false;
  double scale = 1.0;
  double offset = 0.0;
  std::string unit;

  int byteCount() const { return (bit + bits + 7) / 8; }
  // Payload bits the signal occupies (bit 8*k+j = bit j of byte k).
  uint64_t occupancy() const;
  bool matches(const CanFrame& f) const { return f.id == id && f.extended == extended && !f.error && !f.rtr; }
  // False when the frame is too short for the signal.
  bool decodeRaw(const CanFrame& f, int64_t& raw) const;
  bool decode(const CanFrame& f, double& value) const;
  // Writes the raw value into the frame's bytes (other bits untouched).
  void encodeRaw(int64_t raw, CanFrame& f) const;
  // Scales, rounds and saturates to the field's range; false if it saturated
  // or the value was not finite (then 0 is written).
  bool encode(double value, CanFrame& f) const;
  int64_t minRaw() const;
  int64_t maxRaw() const;
};

}  // namespace wheelchair_hw
