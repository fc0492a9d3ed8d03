#include "wheelchair_hw/replay_can_transport.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "wheelchair_hw/lcm_messages.h"

namespace wheelchair_hw {
namespace {

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

ReplayCanTransport::ReplayCanTransport(ReplayLogCursor::Options options) : cursor_(std::move(options)) {}

void ReplayCanTransport::open() {
  state_ = CanErrorState();
  last_stamp_ = 0.0;
  received_ = sent_ = recorded_tx_ = 0;
  open_ = cursor_.open();
  if (!open_) throw std::runtime_error(cursor_.error());
  state_.bus = CanBusState::kErrorActive;
}

void ReplayCanTransport::close() {
  cursor_.close();
  open_ = false;
  state_.bus = CanBusState::kClosed;
}

bool ReplayCanTransport::send(const CanFrame&) {
  if (!open_) return false;
  ++sent_;
  return true;
}

bool ReplayCanTransport::receive(CanFrame& frame, double timeout_s) {
  if (!open_) return false;
  const double deadline = steadyNow() + std::max(0.0, timeout_s);
  for (;;) {
    LcmLogEvent ev;
    const ReplayLogCursor::Result r = cursor_.next(ev, std::max(0.0, deadline - steadyNow()));
    if (r != ReplayLogCursor::Result::kEvent) {
      if (r == ReplayLogCursor::Result::kError) state_.last_error = cursor_.error();
      return false;
    }
    LcmCanFrame m;
    try {
      m = decodeLcmCanFrame(ev.data.data(), ev.data.size());
    } catch (const LcmMessageError& e) {
      cursor_.fail(ev.offset, "event " + std::to_string(ev.eventnum) + " on " + ev.channel + ": " + e.what());
      state_.last_error = cursor_.error();
      ++state_.malformed;
      return false;
    }
    const double stamp = lcmStampSeconds(m.stamp_ns);
    if (m.direction == LcmDirection::kTx) {
      ++recorded_tx_;
      continue;
    }
    if (m.frame.error) {
      state_.apply(m.frame, stamp);
      continue;
    }
    frame = m.frame;
    frame.stamp = stamp;
    last_stamp_ = stamp;
    ++received_;
    return true;
  }
}

}  // namespace wheelchair_hw
