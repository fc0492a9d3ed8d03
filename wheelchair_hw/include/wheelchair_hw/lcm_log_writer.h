#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "wheelchair_hw/lcm_log_event.h"

struct _lcm_eventlog_t;

namespace wheelchair_hw {

// Writes an LCM event log (the format lcm-logger writes, lcm_eventlog_*), so
// that a drive recorded here replays with lcm-logplayer and the other way
// round. Not thread-safe.
class LcmLogWriter {
 public:
  // Creates (truncates) `path`; throws std::runtime_error naming it.
  explicit LcmLogWriter(const std::string& path);
  ~LcmLogWriter();
  LcmLogWriter(const LcmLogWriter&) = delete;
  LcmLogWriter& operator=(const LcmLogWriter&) = delete;

  // Appends one event; throws std::runtime_error naming the file on failure
  // (a channel must be 1..999 bytes, as LCM requires).
  void write(const std::string& channel, int64_t timestamp_us, const uint8_t* data, size_t size);
  void write(const LcmLogEvent& event);
  // Flushes and closes; later writes throw.
  void close();

  int64_t events() const { return events_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  _lcm_eventlog_t* log_ = nullptr;
  int64_t events_ = 0;
};

}  // namespace wheelchair_hw
