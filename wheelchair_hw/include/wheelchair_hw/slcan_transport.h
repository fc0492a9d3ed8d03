#pragma once

#include <deque>
#include <mutex>
#include <string>

#include "wheelchair_hw/adapter_clock.h"
#include "wheelchair_hw/can_clock.h"
#include "wheelchair_hw/can_transport.h"
#include "wheelchair_hw/slcan_parser.h"

namespace wheelchair_hw {

// CAN through a Lawicel SLCAN (serial-line CAN) adapter, as sold for USB:
// a serial device opened raw (termios), or an injected fd (a pty in tests).
// open() sends C\r, S<n>\r, O\r and waits for each ACK; send() writes the
// frame command without waiting (ACKs and NACKs are counted as they arrive).
// Received frames are stamped with the adapter's millisecond stamps (Z1, sent
// before O) mapped onto the host clock; an adapter without them gives the time
// the bytes were read.
class SlcanTransport : public CanTransport {
 public:
  struct Options {
    std::string device = "/dev/ttyACM0";
    int baud = 115200;            // serial speed (USB-CDC adapters ignore it)
    int bitrate = 500000;         // CAN bitrate
    double command_timeout_s = 0.5;
    bool timestamps = true;       // ask for the adapter's stamps (Z1)
    CanClock clock;               // frame stamps; default steady clock
  };

  explicit SlcanTransport(Options options);
  // Takes ownership of fd (closed by close()); a tty is set to raw mode.
  SlcanTransport(int fd, Options options);
  ~SlcanTransport() override;
  SlcanTransport(const SlcanTransport&) = delete;
  SlcanTransport& operator=(const SlcanTransport&) = delete;

  void open() override;
  void close() override;
  bool isOpen() const override;
  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame, double timeout_s) override;
  CanErrorState errorState() const override;
  SlcanParser::Stats parserStats() const;

 private:
  // Reads what is there (waiting up to timeout_s) and handles its events.
  bool pump(double timeout_s);
  // Sends a command and waits for its ACK; throws on NACK or timeout.
  void command(const std::string& text, bool required);
  bool writeAll(const std::string& text);
  double now() const;

  Options options_;
  bool injected_ = false;
  int fd_ = -1;
  bool open_ = false;
  mutable std::mutex mutex_;
  SlcanParser parser_;
  AdapterClock adapter_clock_;
  std::deque<CanFrame> frames_;
  uint64_t acks_seen_ = 0;
  uint64_t nacks_seen_ = 0;
  CanErrorState state_;
};

}  // namespace wheelchair_hw
