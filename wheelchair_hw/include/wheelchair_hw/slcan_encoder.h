#pragma once

#include <string>

#include "wheelchair_hw/can_frame.h"

namespace wheelchair_hw {

// Lawicel SLCAN commands sent to the adapter.
class SlcanEncoder {
 public:
  // tIIIL<data>\r, TIIIIIIIIL<data>\r, rIIIL\r or RIIIIIIIIL\r; empty for an
  // error frame or an id out of range.
  static std::string frame(const CanFrame& frame);
  // S<n>\r for a standard bitrate (10k..1M); empty if the bitrate has no code.
  static std::string bitrate(int bits_per_second);
};

}  // namespace wheelchair_hw
