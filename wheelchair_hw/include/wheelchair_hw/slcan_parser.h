#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "wheelchair_hw/can_frame.h"

namespace wheelchair_hw {

// Incremental parser of what a Lawicel SLCAN adapter sends back: received
// frames (tIIIL.., TIIIIIIIIL.., rIIIL, RIIIIIIIIL, optional 4-digit
// timestamp), command ACK (\r), NACK (\a), transmit ACK (z\r, Z\r), status
// flags (Fxx\r) and version/serial replies. Bytes may come in any chunks;
// garbage is skipped up to the next terminator and counted, and a valid frame
// after garbage on the same line is still recovered.
class SlcanParser {
 public:
  struct Event {
    enum class Type { kFrame, kAck, kNack, kTransmitAck, kStatus, kInfo };
    Type type = Type::kAck;
    CanFrame frame;    // kFrame
    int timestamp_ms = -1;  // kFrame: the adapter's stamp (option Z1), or -1
    uint8_t status = 0;  // kStatus: the F flags byte
    std::string text;  // kInfo: the whole line (V..., v..., N...)
  };

  struct Stats {
    uint64_t bytes = 0;
    uint64_t frames = 0;
    uint64_t acks = 0;
    uint64_t nacks = 0;
    uint64_t errors = 0;  // lines dropped as garbage, over-long lines
  };

  static constexpr std::size_t kMaxLine = 32;  // T + 8 id + 1 dlc + 16 data + 4 stamp = 30

  // Appends the events completed by these bytes to `out`.
  void feed(const uint8_t* data, std::size_t size, std::vector<Event>& out);
  void reset();
  const Stats& stats() const { return stats_; }

  // Parses one frame line without its terminator ("t1232AABB"); false if
  // invalid. A trailing 4-digit stamp goes to *timestamp_ms (else -1).
  static bool parseFrame(const char* line, std::size_t size, CanFrame& frame, int* timestamp_ms = nullptr);

 private:
  void finishLine(std::vector<Event>& out);
  bool parseLine(const char* line, std::size_t size, Event& event) const;

  std::string line_;
  bool overflow_ = false;  // the current line grew past kMaxLine: drop it
  Stats stats_;
};

}  // namespace wheelchair_hw
