#pragma once

#include <mutex>
#include <string>

#include "wheelchair_hw/can_clock.h"
#include "wheelchair_hw/can_transport.h"

namespace wheelchair_hw {

// Linux SocketCAN raw socket (PF_CAN, SOCK_RAW, CAN_RAW) with error frames
// enabled, or an injected file descriptor carrying 16-byte struct can_frame
// records (a socketpair in tests: no vcan needed). Received frames carry the
// kernel's arrival stamp (SO_TIMESTAMP) moved onto `clock`, so frames that
// queued while the reader was busy keep the times they came in.
//
// Bus-off: the state is reported, sending is refused for recovery_interval_s,
// then the transport resumes (a CAN_ERR_RESTARTED frame resumes at once). On a
// real interface the socket is also reopened; the controller itself restarts
// through the kernel's restart-ms setting (ip link set can0 type can restart-ms 100).
class SocketCanTransport : public CanTransport {
 public:
  struct Options {
    std::string interface = "can0";
    double recovery_interval_s = 0.5;
    bool deliver_error_frames = false;  // also return error frames from receive()
    CanClock clock;                     // default: steady clock
  };

  explicit SocketCanTransport(Options options);
  // Takes ownership of fd (closed by close()); open() then only sets state.
  SocketCanTransport(int fd, Options options);
  ~SocketCanTransport() override;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  void open() override;
  void close() override;
  bool isOpen() const override;
  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame, double timeout_s) override;
  CanErrorState errorState() const override;

  // 16-byte struct can_frame record <-> CanFrame.
  static void toRecord(const CanFrame& frame, uint8_t record[16]);
  static CanFrame fromRecord(const uint8_t record[16]);

 private:
  int openSocket() const;
  double now() const;
  void updateRecovery();

  Options options_;
  bool injected_ = false;
  int fd_ = -1;
  mutable std::mutex mutex_;
  CanErrorState state_;
};

}  // namespace wheelchair_hw
