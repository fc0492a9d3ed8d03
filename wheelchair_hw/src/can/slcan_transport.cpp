#include "wheelchair_hw/slcan_transport.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "wheelchair_hw/slcan_encoder.h"

namespace wheelchair_hw {
namespace {

speed_t baudConstant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 2000000: return B2000000;
    case 3000000: return B3000000;
    default: return 0;
  }
}

// Raw 8N1, no flow control, non-blocking reads; the speed only for a real device.
void makeRaw(int fd, int baud, bool set_speed, const std::string& where) {
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) {
    throw std::runtime_error(where + "tcgetattr failed: " + std::strerror(errno));
  }
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~(CRTSCTS | CSTOPB);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (set_speed) {
    const speed_t speed = baudConstant(baud);
    if (speed == 0) throw std::runtime_error(where + "unsupported baud rate " + std::to_string(baud));
    cfsetispeed(&tio, speed);
    cfsetospeed(&tio, speed);
  }
  if (tcsetattr(fd, TCSANOW, &tio) != 0) {
    throw std::runtime_error(where + "tcsetattr failed: " + std::strerror(errno));
  }
  tcflush(fd, TCIOFLUSH);
}

}  // namespace

SlcanTransport::SlcanTransport(Options options) : options_(std::move(options)) {}

SlcanTransport::SlcanTransport(int fd, Options options)
    : options_(std::move(options)), injected_(true), fd_(fd) {}

SlcanTransport::~SlcanTransport() {
  try {
    close();
  } catch (...) {
  }
}

double SlcanTransport::now() const { return options_.clock ? options_.clock() : steadySeconds(); }

bool SlcanTransport::writeAll(const std::string& text) {
  std::size_t done = 0;
  const double deadline = steadySeconds() + options_.command_timeout_s;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (steadySeconds() > deadline) return false;
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 5);
    } else {
      return false;
    }
  }
  return true;
}

bool SlcanTransport::pump(double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  const int ms = timeout_s > 0 ? static_cast<int>(std::ceil(timeout_s * 1000.0)) : 0;
  int r = ::poll(&p, 1, ms);
  if (r < 0 && errno == EINTR) return true;
  if (r <= 0) return false;
  if (!(p.revents & POLLIN)) {
    if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) {
      // A pty whose other side is gone keeps reporting POLLHUP: do not spin.
      ::usleep(static_cast<useconds_t>(std::min(timeout_s, 0.01) * 1e6));
    }
    return false;
  }
  uint8_t buf[512];
  const ssize_t n = ::read(fd_, buf, sizeof(buf));
  if (n <= 0) return false;
  const double read_at = now();
  std::vector<SlcanParser::Event> events;
  std::lock_guard<std::mutex> lock(mutex_);
  const uint64_t errors_before = parser_.stats().errors;
  parser_.feed(buf, static_cast<std::size_t>(n), events);
  state_.malformed += parser_.stats().errors - errors_before;
  for (const auto& e : events) {
    switch (e.type) {
      case SlcanParser::Event::Type::kFrame:
        if (frames_.size() >= 4096) {
          frames_.pop_front();
          ++state_.rx_overflows;
        }
        frames_.push_back(e.frame);
        frames_.back().stamp = e.timestamp_ms >= 0
                                   ? adapter_clock_.toHost(static_cast<uint32_t>(e.timestamp_ms), read_at)
                                   : read_at;
        break;
      case SlcanParser::Event::Type::kAck:
      case SlcanParser::Event::Type::kTransmitAck:
        ++acks_seen_;
        break;
      case SlcanParser::Event::Type::kNack:
        ++nacks_seen_;
        if (open_) {
          ++state_.tx_errors;
          state_.last_error = "adapter refused a frame (NACK)";
        }
        break;
      case SlcanParser::Event::Type::kStatus: {
        const uint8_t f = e.status;
        if (f & 0x03) ++state_.rx_overflows;  // RX or TX FIFO full
        if (f & 0x08) ++state_.rx_overflows;  // data overrun
        if (f & 0x80) ++state_.protocol_errors;
        if (f & 0x20) {
          state_.bus = CanBusState::kErrorPassive;
        } else if (f & 0x04) {
          state_.bus = CanBusState::kErrorWarning;
        } else if (open_) {
          state_.bus = CanBusState::kErrorActive;
        }
        if (f) {
          char text[48];
          std::snprintf(text, sizeof(text), "adapter status flags 0x%02X", f);
          state_.last_error = text;
        }
        break;
      }
      case SlcanParser::Event::Type::kInfo:
        break;
    }
  }
  return true;
}

void SlcanTransport::command(const std::string& text, bool required) {
  uint64_t acks, nacks;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    acks = acks_seen_;
    nacks = nacks_seen_;
  }
  const std::string name = text.substr(0, text.size() - 1);
  if (!writeAll(text)) {
    throw std::runtime_error("SLCAN: cannot write command " + name + ": " + std::strerror(errno));
  }
  const double deadline = steadySeconds() + options_.command_timeout_s;
  while (true) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (acks_seen_ > acks) return;
      if (nacks_seen_ > nacks) {
        if (!required) return;
        throw std::runtime_error("SLCAN: adapter refused command " + name + " (NACK)");
      }
    }
    const double left = deadline - steadySeconds();
    if (left <= 0) break;
    pump(left);
  }
  if (required) throw std::runtime_error("SLCAN: no answer to command " + name);
}

void SlcanTransport::open() {
  if (open_) return;
  const std::string where = "SLCAN device '" + (injected_ ? std::string("<fd>") : options_.device) + "': ";
  const std::string rate = SlcanEncoder::bitrate(options_.bitrate);
  if (rate.empty()) throw std::runtime_error(where + "unsupported CAN bitrate " + std::to_string(options_.bitrate));
  if (!injected_ && fd_ < 0) {
    fd_ = ::open(options_.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error(where + "open failed: " + std::strerror(errno));
  }
  if (fd_ < 0) throw std::runtime_error(where + "injected file descriptor already closed");
  try {
    const int flags = fcntl(fd_, F_GETFL);
    if (flags >= 0) fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
    if (isatty(fd_)) makeRaw(fd_, options_.baud, !injected_, where);
    // Empty lines end any half-sent command; their replies are drained.
    if (!writeAll("\r\r\r")) throw std::runtime_error(where + "write failed: " + std::strerror(errno));
    // Wait for the three replies (ACK or NACK, adapters differ) or a short while.
    uint64_t before = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      before = acks_seen_ + nacks_seen_;
    }
    const double drain_until = steadySeconds() + std::min(0.25, options_.command_timeout_s);
    while (steadySeconds() < drain_until) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (acks_seen_ + nacks_seen_ >= before + 3) break;
      }
      pump(drain_until - steadySeconds());
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      parser_.reset();
      frames_.clear();
      adapter_clock_.reset();
    }
    command("C\r", false);  // close the channel if it was left open
    command(rate, true);
    if (options_.timestamps) command("Z1\r", false);  // optional: not every adapter has stamps
    command("O\r", true);
  } catch (...) {
    if (!injected_) {
      ::close(fd_);
      fd_ = -1;
    }
    throw;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  open_ = true;
  state_.bus = CanBusState::kErrorActive;
}

void SlcanTransport::close() {
  if (fd_ >= 0) {
    if (open_) writeAll("C\r");
    ::close(fd_);
  }
  fd_ = -1;
  std::lock_guard<std::mutex> lock(mutex_);
  open_ = false;
  state_.bus = CanBusState::kClosed;
}

bool SlcanTransport::isOpen() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return open_;
}

bool SlcanTransport::send(const CanFrame& frame) {
  if (!isOpen()) return false;
  const std::string text = SlcanEncoder::frame(frame);
  if (text.empty() || !writeAll(text)) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++state_.tx_errors;
    state_.last_error = text.empty() ? "frame cannot be sent over SLCAN" : "serial write failed";
    return false;
  }
  return true;
}

bool SlcanTransport::receive(CanFrame& frame, double timeout_s) {
  const double deadline = steadySeconds() + std::max(0.0, timeout_s);
  while (true) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!open_) return false;
      if (!frames_.empty()) {
        frame = frames_.front();
        frames_.pop_front();
        return true;
      }
    }
    const double left = deadline - steadySeconds();
    if (left <= 0) return false;
    pump(left);
  }
}

CanErrorState SlcanTransport::errorState() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

SlcanParser::Stats SlcanTransport::parserStats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return parser_.stats();
}

}  // namespace wheelchair_hw
