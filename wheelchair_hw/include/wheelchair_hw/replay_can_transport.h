#pragma once

#include <cstdint>
#include <string>

#include "wheelchair_hw/can_transport.h"
#include "wheelchair_hw/replay_log_cursor.h"

namespace wheelchair_hw {

// A CanTransport that plays back the frames of one bus recorded in an LCM
// log (LcmTraffic's HW_CAN_<bus>): received frames come out of receive() in
// order, recorded error frames update errorState(), recorded tx frames (what
// the host sent) are skipped, and send() only counts. A bad log ends the
// replay: receive() returns false and error() names the file and offset.
class ReplayCanTransport : public CanTransport {
 public:
  explicit ReplayCanTransport(ReplayLogCursor::Options options);

  // Throws std::runtime_error naming the file when it cannot be opened.
  void open() override;
  void close() override;
  bool isOpen() const override { return open_; }
  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame, double timeout_s) override;
  CanErrorState errorState() const override { return state_; }

  // The recorded stamp (s) of the last frame handed out.
  double lastStamp() const { return last_stamp_; }
  bool finished() const { return cursor_.finished(); }
  const std::string& error() const { return cursor_.error(); }
  uint64_t framesReceived() const { return received_; }
  uint64_t framesSent() const { return sent_; }
  uint64_t recordedTxFrames() const { return recorded_tx_; }

 private:
  ReplayLogCursor cursor_;
  bool open_ = false;
  CanErrorState state_;
  double last_stamp_ = 0.0;
  uint64_t received_ = 0;
  uint64_t sent_ = 0;
  uint64_t recorded_tx_ = 0;
};

}  // namespace wheelchair_hw
