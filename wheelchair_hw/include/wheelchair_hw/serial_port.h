#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace wheelchair_hw {

// A serial port in raw mode (termios): 8N1, no flow control, non-blocking
// reads with a timeout. Also wraps an fd that is already open (a pty in tests).
class SerialPort {
 public:
  SerialPort() = default;
  // Takes ownership of `fd`; `name` is used in error messages.
  SerialPort(int fd, std::string name);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Opens `device` at `baud` (any standard rate; others such as 256000 via
  // termios2/BOTHER). Throws std::runtime_error naming the device.
  void open(const std::string& device, int baud);
  // Raw mode and baud on the current fd; throws like open().
  void configure(int baud);
  void close();
  bool isOpen() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  const std::string& name() const { return name_; }

  // Reads up to `size` bytes, waiting at most timeout_s. Returns the count,
  // 0 on timeout, -1 on error, end of file or hangup (see lastError()).
  long read(uint8_t* buf, size_t size, double timeout_s);
  // Writes every byte (waiting while the output is full); false on error.
  bool writeAll(const uint8_t* data, size_t size, double timeout_s = 1.0);
  // Discards unread input.
  void flushInput();
  // DTR line: set (asserted) or cleared. False when the device has no modem
  // lines (a pty) or on error.
  bool setDtr(bool on);

  const std::string& lastError() const { return error_; }

 private:
  bool fail(const std::string& what);

  int fd_ = -1;
  std::string name_;
  std::string error_;
};

}  // namespace wheelchair_hw
