#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "wheelchair_hw/lcm_log_event.h"

struct _lcm_eventlog_t;

namespace wheelchair_hw {

// A log that cannot be read on: names the file and the byte offset.
class LcmLogError : public std::runtime_error {
 public:
  LcmLogError(const std::string& file, uint64_t offset, const std::string& what)
      : std::runtime_error("LCM log " + file + ", byte " + std::to_string(offset) + ": " + what),
        file_(file),
        offset_(offset) {}
  const std::string& file() const { return file_; }
  uint64_t offset() const { return offset_; }

 private:
  std::string file_;
  uint64_t offset_;
};

// Reads an LCM event log in order (lcm_eventlog_*). Unlike the bare
// lcm_eventlog reader, which skips garbage silently and stops without saying
// why, every event header is checked first: garbage, a truncated event or an
// impossible length is an LcmLogError with the file and the byte offset.
class LcmLogReader {
 public:
  // Opens `path`; throws LcmLogError (offset 0) when it cannot be opened.
  explicit LcmLogReader(const std::string& path);
  ~LcmLogReader();
  LcmLogReader(const LcmLogReader&) = delete;
  LcmLogReader& operator=(const LcmLogReader&) = delete;

  // The next event; false at a clean end of the file. Throws LcmLogError.
  bool next(LcmLogEvent& event);

  const std::string& path() const { return path_; }
  uint64_t size() const { return size_; }
  // Byte offset of the next event.
  uint64_t offset() const { return offset_; }
  int64_t events() const { return events_; }

  static constexpr uint32_t kMagic = 0xEDA1DA01u;
  static constexpr size_t kHeaderSize = 28;  // magic, eventnum, timestamp, 2 lengths
  static constexpr int32_t kMaxChannel = 1000;  // LCM's own bound (exclusive)

 private:
  std::string path_;
  _lcm_eventlog_t* log_ = nullptr;
  uint64_t size_ = 0;
  uint64_t offset_ = 0;
  int64_t events_ = 0;
};

}  // namespace wheelchair_hw
