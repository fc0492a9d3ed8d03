#include "wheelchair_hw/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace wheelchair_hw {
namespace {

// The kernel's struct termios2 (asm-generic/termbits.h), declared here
// because <asm/termbits.h> clashes with glibc's <termios.h>.
struct KernelTermios2 {
  tcflag_t c_iflag;
  tcflag_t c_oflag;
  tcflag_t c_cflag;
  tcflag_t c_lflag;
  cc_t c_line;
  cc_t c_cc[19];
  speed_t c_ispeed;
  speed_t c_ospeed;
};

#if defined(__linux__) && (defined(__x86_64__) || defined(__i386__) || defined(__aarch64__) || \
                           defined(__arm__) || defined(__riscv))
#define WHEELCHAIR_HAVE_TERMIOS2 1
constexpr unsigned long kTcGets2 = _IOR('T', 0x2A, KernelTermios2);
constexpr unsigned long kTcSets2 = _IOW('T', 0x2B, KernelTermios2);
constexpr tcflag_t kBother = 0010000;
#endif

speed_t standardSpeed(int baud) {
  switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1152000: return B1152000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    default: return 0;
  }
}

std::string errnoText() { return std::strerror(errno); }

}  // namespace

SerialPort::SerialPort(int fd, std::string name) : fd_(fd), name_(std::move(name)) {
  if (fd_ >= 0) {
    const int flags = ::fcntl(fd_, F_GETFL);
    if (flags >= 0) ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
  }
}

SerialPort::~SerialPort() { close(); }

void SerialPort::open(const std::string& device, int baud) {
  close();
  name_ = device;
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error("serial port " + device + ": cannot open: " + errnoText());
  try {
    configure(baud);
  } catch (...) {
    close();
    throw;
  }
}

void SerialPort::configure(int baud) {
  if (fd_ < 0) throw std::runtime_error("serial port " + name_ + ": not open");
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0)
    throw std::runtime_error("serial port " + name_ + ": not a terminal: " + errnoText());
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~(CRTSCTS | CSTOPB | PARENB);
  tio.c_iflag &= ~(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  const speed_t speed = standardSpeed(baud);
  if (speed != 0) {
    ::cfsetispeed(&tio, speed);
    ::cfsetospeed(&tio, speed);
  }
  if (::tcsetattr(fd_, TCSANOW, &tio) != 0)
    throw std::runtime_error("serial port " + name_ + ": cannot set raw mode: " + errnoText());
  if (speed != 0) return;
#ifdef WHEELCHAIR_HAVE_TERMIOS2
  KernelTermios2 t2{};
  if (::ioctl(fd_, kTcGets2, &t2) != 0)
    throw std::runtime_error("serial port " + name_ + ": baud " + std::to_string(baud) +
                             " needs termios2 (TCGETS2 failed: " + errnoText() + ")");
  t2.c_cflag &= ~static_cast<tcflag_t>(CBAUD);
  t2.c_cflag |= kBother;
  t2.c_ispeed = static_cast<speed_t>(baud);
  t2.c_ospeed = static_cast<speed_t>(baud);
  if (::ioctl(fd_, kTcSets2, &t2) != 0)
    throw std::runtime_error("serial port " + name_ + ": cannot set baud " + std::to_string(baud) +
                             " (TCSETS2: " + errnoText() + ")");
#else
  throw std::runtime_error("serial port " + name_ + ": baud " + std::to_string(baud) +
                           " is not a standard rate and termios2 is not available here");
#endif
}

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SerialPort::fail(const std::string& what) {
  error_ = "serial port " + name_ + ": " + what;
  return false;
}

long SerialPort::read(uint8_t* buf, size_t size, double timeout_s) {
  if (fd_ < 0) {
    fail("not open");
    return -1;
  }
  pollfd p{fd_, POLLIN, 0};
  const int ms = timeout_s <= 0.0 ? 0 : static_cast<int>(timeout_s * 1000.0 + 0.5);
  const int r = ::poll(&p, 1, ms);
  if (r < 0) {
    if (errno == EINTR) return 0;
    fail("poll: " + errnoText());
    return -1;
  }
  if (r == 0) return 0;
  if (p.revents & POLLIN) {
    const ssize_t n = ::read(fd_, buf, size);
    if (n > 0) return n;
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
    fail(n == 0 ? "end of file (device gone)" : "read: " + errnoText());
    return -1;
  }
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) {
    fail("hangup (device gone)");
    return -1;
  }
  return 0;
}

bool SerialPort::writeAll(const uint8_t* data, size_t size, double timeout_s) {
  if (fd_ < 0) return fail("not open");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) return fail("write: " + errnoText());
    if (std::chrono::steady_clock::now() > deadline) return fail("write timed out");
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, 10);
    if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) return fail("hangup while writing");
  }
  return true;
}

void SerialPort::flushInput() {
  if (fd_ >= 0) ::tcflush(fd_, TCIFLUSH);
}

bool SerialPort::setDtr(bool on) {
  if (fd_ < 0) return fail("not open");
  int bits = TIOCM_DTR;
  if (::ioctl(fd_, on ? TIOCMBIS : TIOCMBIC, &bits) != 0)
    return fail(std::string("cannot ") + (on ? "set" : "clear") + " DTR: " + errnoText());
  return true;
}

}  // namespace wheelchair_hw
