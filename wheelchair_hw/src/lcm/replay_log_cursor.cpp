#include "wheelchair_hw/replay_log_cursor.h"

#include <algorithm>
#include <chrono>
#include <thread>

namespace wheelchair_hw {
namespace {

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

ReplayLogCursor::ReplayLogCursor(Options options) : options_(std::move(options)) {}

ReplayLogCursor::~ReplayLogCursor() = default;

bool ReplayLogCursor::open() {
  close();
  error_.clear();
  finished_ = false;
  have_pending_ = false;
  paced_ = false;
  events_ = skipped_ = 0;
  try {
    reader_ = std::make_unique<LcmLogReader>(options_.log_path);
  } catch (const std::exception& e) {
    error_ = e.what();
    return false;
  }
  return true;
}

void ReplayLogCursor::close() { reader_.reset(); }

void ReplayLogCursor::fail(uint64_t offset, const std::string& what) {
  error_ = LcmLogError(options_.log_path, offset, what).what();
  finished_ = true;
  have_pending_ = false;
}

ReplayLogCursor::Result ReplayLogCursor::next(LcmLogEvent& event, double timeout_s) {
  if (!error_.empty()) return Result::kError;
  if (!reader_) {
    error_ = "LCM log " + options_.log_path + ": not open";
    return Result::kError;
  }
  while (!have_pending_) {
    if (finished_) return Result::kEnd;
    try {
      if (!reader_->next(pending_)) {
        finished_ = true;
        return Result::kEnd;
      }
    } catch (const std::exception& e) {
      error_ = e.what();
      finished_ = true;
      return Result::kError;
    }
    if (pending_.channel == options_.channel) {
      have_pending_ = true;
    } else {
      ++skipped_;
    }
  }
  if (options_.realtime) {
    const double now = steadyNow();
    if (!paced_) {
      paced_ = true;
      wall_origin_ = now;
      log_origin_us_ = pending_.timestamp_us;
    }
    const double speed = options_.speed > 0.0 ? options_.speed : 1.0;
    const double due = wall_origin_ + static_cast<double>(pending_.timestamp_us - log_origin_us_) * 1e-6 / speed;
    if (due > now) {
      const double wait = std::min(due - now, std::max(0.0, timeout_s));
      std::this_thread::sleep_for(std::chrono::duration<double>(wait));
      if (due > now + wait) return Result::kTimeout;
    }
  }
  event = std::move(pending_);
  have_pending_ = false;
  ++events_;
  return Result::kEvent;
}

}  // namespace wheelchair_hw
