#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace wheelchair_hw {

// One event of an LCM log file (what lcm-logger records per message).
struct LcmLogEvent {
  int64_t eventnum = 0;
  int64_t timestamp_us = 0;  // when it was received, µs since the epoch
  std::string channel;
  std::vector<uint8_t> data;
  uint64_t offset = 0;  // byte offset of the event in the file
};

}  // namespace wheelchair_hw
