#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "wheelchair_hw/lcm_log_event.h"
#include "wheelchair_hw/lcm_log_reader.h"

namespace wheelchair_hw {

// The events of one channel of an LCM log, in order, either as fast as they
// are asked for or paced by their recorded timestamps (real time, or scaled
// by `speed`). What the replay backends read from. Never throws: a bad log
// ends the replay with error() naming the file and the byte offset.
class ReplayLogCursor {
 public:
  struct Options {
    std::string log_path;
    std::string channel;
    bool realtime = false;  // false: as fast as possible
    double speed = 1.0;     // with realtime: 2 = twice as fast as recorded
  };

  enum class Result { kEvent, kTimeout, kEnd, kError };

  explicit ReplayLogCursor(Options options);
  ~ReplayLogCursor();

  // Opens (again: from the start) the log; false with error().
  bool open();
  void close();
  bool isOpen() const { return reader_ != nullptr; }

  // The next event of the channel; with realtime, waits at most timeout_s
  // for it to fall due (kTimeout keeps it for the next call).
  Result next(LcmLogEvent& event, double timeout_s);

  // Ends the replay with an error about the event at `offset` (e.g. a
  // message that does not decode).
  void fail(uint64_t offset, const std::string& what);

  bool finished() const { return finished_; }
  const std::string& error() const { return error_; }
  uint64_t events() const { return events_; }                // of the channel, handed out
  uint64_t otherChannelEvents() const { return skipped_; }  // skipped
  const Options& options() const { return options_; }

 private:
  Options options_;
  std::unique_ptr<LcmLogReader> reader_;
  LcmLogEvent pending_;
  bool have_pending_ = false;
  bool finished_ = false;
  std::string error_;
  bool paced_ = false;  // the pacing origin is set
  double wall_origin_ = 0.0;
  int64_t log_origin_us_ = 0;
  uint64_t events_ = 0;
  uint64_t skipped_ = 0;
};

}  // namespace wheelchair_hw
