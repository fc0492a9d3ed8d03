#pragma once

#include <map>
#include <string>
#include <vector>

#include "wheelchair_hw/can_frame.h"
#include "wheelchair_hw/can_signal.h"

namespace wheelchair_hw {

// The CAN signals of the drive base, loaded from YAML in the spirit of a DBC:
//
//   version: 1
//   signals:
//     - {name: left_encoder_ticks, id: 0x181, byte: 0, bytes: 4, byte_order: little, signed: true}
//
// Per signal: name, id, extended (false), byte (offset), bytes (1..8) or bits
// (1..64, with bit: 0..7 the shift), byte_order (little|big), signed (false),
// scale (1), offset (0), unit. Errors (ConfigError) name the file and the key:
// unknown keys, fields outside the 8-byte payload, overlapping fields,
// duplicate names.
class SignalMap {
 public:
  static SignalMap load(const std::string& file);
  static SignalMap parse(const std::string& yaml_text, const std::string& file);

  const std::vector<CanSignal>& signals() const { return signals_; }
  const CanSignal* find(const std::string& name) const;

  // Decodes every signal carried by this frame into values (by name); returns
  // how many were decoded.
  std::size_t decode(const CanFrame& frame, std::map<std::string, double>& values) const;
  // Builds the frames carrying these signals (unnamed signals of the same
  // frames are 0 raw); throws std::invalid_argument on an unknown name.
  std::vector<CanFrame> encode(const std::map<std::string, double>& values) const;
  // The data length of a frame id: the end of its last signal.
  int frameLength(uint32_t id, bool extended) const;

 private:
  std::vector<CanSignal> signals_;
};

}  // namespace wheelchair_hw
