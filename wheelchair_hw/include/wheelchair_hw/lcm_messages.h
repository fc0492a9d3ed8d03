#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "wheelchair_hw/can_frame.h"

namespace wheelchair_hw {

// The HAL's raw traffic as published on LCM (see LcmTraffic) and recorded by
// lcm-logger. Each message is self-describing: byte 0 names the kind ('S'
// serial chunk, 'C' CAN frame, 'M' motor command), byte 1 is the format
// version (kLcmMessageVersion), then little-endian fields:
//
//   'S' v1: int64 stamp_ns, uint8 direction (0 rx, 1 tx), uint32 n, n bytes
//   'C' v1: int64 stamp_ns, uint32 id, uint8 flags (bit 0 extended, 1 rtr,
//           2 error frame, 3 tx), uint8 dlc (0..8), dlc data bytes
//   'M' v1: int64 stamp_ns, float64 left, float64 right (wheel rad/s)
//
// Stamps are nanoseconds on the clock the HAL stamps its data with.
constexpr uint8_t kLcmMessageVersion = 1;
constexpr uint8_t kLcmSerialChunkTag = 'S';
constexpr uint8_t kLcmCanFrameTag = 'C';
constexpr uint8_t kLcmMotorCommandTag = 'M';

enum class LcmDirection : uint8_t { kRx = 0, kTx = 1 };

// Bytes read from (rx) or written to (tx) one serial port.
struct LcmSerialChunk {
  int64_t stamp_ns = 0;
  LcmDirection direction = LcmDirection::kRx;
  std::vector<uint8_t> bytes;
};

// One frame received from (rx) or sent to (tx) one CAN bus.
struct LcmCanFrame {
  int64_t stamp_ns = 0;
  LcmDirection direction = LcmDirection::kRx;
  CanFrame frame;
};

// A wheel velocity command as sent to the base.
struct LcmMotorCommand {
  int64_t stamp_ns = 0;
  double left = 0.0;   // rad/s
  double right = 0.0;  // rad/s
};

// A message that does not decode: `offset()` is the byte in the message
// where decoding stopped (e.g. where a truncated message ends).
class LcmMessageError : public std::runtime_error {
 public:
  LcmMessageError(const std::string& what, size_t offset)
      : std::runtime_error(what + " (at byte " + std::to_string(offset) + " of the message)"),
        offset_(offset) {}
  size_t offset() const { return offset_; }

 private:
  size_t offset_;
};

// Pure encoding and decoding of the messages (no LCM needed). Decoding throws
// LcmMessageError on a truncated message, a wrong kind, an unknown version,
// a bad field or trailing bytes.
std::vector<uint8_t> encodeLcmMessage(const LcmSerialChunk& m);
std::vector<uint8_t> encodeLcmMessage(const LcmCanFrame& m);
std::vector<uint8_t> encodeLcmMessage(const LcmMotorCommand& m);
LcmSerialChunk decodeLcmSerialChunk(const uint8_t* data, size_t size);
LcmCanFrame decodeLcmCanFrame(const uint8_t* data, size_t size);
LcmMotorCommand decodeLcmMotorCommand(const uint8_t* data, size_t size);

// Seconds <-> nanoseconds, rounded to the nearest nanosecond.
int64_t lcmStampNs(double seconds);
double lcmStampSeconds(int64_t ns);

}  // namespace wheelchair_hw
