#include "wheelchair_hw/can_socket_transport.h"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace wheelchair_hw {
namespace {

// Frames older than this by the kernel's stamp are taken as clock trouble.
constexpr double kMaxFrameAgeS = 10.0;

// One record from fd (recvmsg on a socket, read otherwise), with the kernel's
// SO_TIMESTAMP arrival time in `stamp` when there is one.
ssize_t receiveRecord(int fd, uint8_t* record, std::size_t size, double& stamp) {
  iovec iov{record, size};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof(control);
  ssize_t n = ::recvmsg(fd, &msg, MSG_DONTWAIT);
  if (n < 0 && errno == ENOTSOCK) return ::read(fd, record, size);
  if (n < 0) return n;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMP && c->cmsg_len >= CMSG_LEN(sizeof(timeval))) {
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(c), sizeof(tv));
      stamp = static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec);
    }
  }
  return n;
}

// Asks for kernel arrival stamps; false when the descriptor has none (a pipe).
bool enableTimestamps(int fd) {
  const int on = 1;
  return setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof(on)) == 0;
}

}  // namespace


static_assert(sizeof(struct can_frame) == 16, "struct can_frame must be 16 bytes");

SocketCanTransport::SocketCanTransport(Options options) : options_(std::move(options)) {}

SocketCanTransport::SocketCanTransport(int fd, Options options)
    : options_(std::move(options)), injected_(true), fd_(fd) {}

SocketCanTransport::~SocketCanTransport() { close(); }

double SocketCanTransport::now() const { return options_.clock ? options_.clock() : steadySeconds(); }

int SocketCanTransport::openSocket() const {
  const std::string where = "SocketCAN interface '" + options_.interface + "': ";
  if (options_.interface.empty() || options_.interface.size() >= IFNAMSIZ) {
    throw std::runtime_error(where + "invalid interface name");
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int err = errno;
    std::string msg = where + "socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: " + std::strerror(err);
    if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT) {
      msg += " (this kernel has no SocketCAN; use the SLCAN transport or load the can/can-raw modules)";
    }
    throw std::runtime_error(msg);
  }
  const unsigned index = if_nametoindex(options_.interface.c_str());
  if (index == 0) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error(where + "no such interface (" + std::strerror(err) + ")");
  }
  const can_err_mask_t mask = CAN_ERR_MASK;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask)) != 0) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error(where + "setsockopt(CAN_RAW_ERR_FILTER) failed: " + std::strerror(err));
  }
  enableTimestamps(fd);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error(where + "bind failed: " + std::strerror(err));
  }
  return fd;
}

void SocketCanTransport::open() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (injected_) {
    if (fd_ < 0) throw std::runtime_error("SocketCAN: injected file descriptor already closed");
    enableTimestamps(fd_);
  } else if (fd_ < 0) {
    fd_ = openSocket();
  }
  state_.bus = CanBusState::kErrorActive;
}

void SocketCanTransport::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  state_.bus = CanBusState::kClosed;
}

bool SocketCanTransport::isOpen() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fd_ >= 0 && state_.bus != CanBusState::kClosed;
}

CanErrorState SocketCanTransport::errorState() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

void SocketCanTransport::toRecord(const CanFrame& f, uint8_t record[16]) {
  struct can_frame cf;
  std::memset(&cf, 0, sizeof(cf));
  cf.can_id = f.extended ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
  if (f.rtr) cf.can_id |= CAN_RTR_FLAG;
  if (f.error) cf.can_id = (f.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  cf.can_dlc = std::min<uint8_t>(f.dlc, 8);
  if (!f.rtr) std::memcpy(cf.data, f.data.data(), cf.can_dlc);
  if (f.error) std::memcpy(cf.data, f.data.data(), 8);
  std::memcpy(record, &cf, 16);
}

CanFrame SocketCanTransport::fromRecord(const uint8_t record[16]) {
  struct can_frame cf;
  std::memcpy(&cf, record, 16);
  CanFrame f;
  f.error = (cf.can_id & CAN_ERR_FLAG) != 0;
  f.extended = !f.error && (cf.can_id & CAN_EFF_FLAG) != 0;
  f.rtr = !f.error && (cf.can_id & CAN_RTR_FLAG) != 0;
  if (f.error) {
    f.id = cf.can_id & CAN_ERR_MASK;
  } else {
    f.id = cf.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  }
  f.dlc = std::min<uint8_t>(cf.can_dlc, 8);
  // Error frames always carry 8 bytes of detail.
  const int n = f.error ? 8 : (f.rtr ? 0 : f.dlc);
  std::memcpy(f.data.data(), cf.data, n);
  return f;
}

// Called with the mutex held: leaves bus-off when the recovery interval is over.
void SocketCanTransport::updateRecovery() {
  if (state_.bus != CanBusState::kBusOff) return;
  if (now() - state_.bus_off_since < options_.recovery_interval_s) return;
  if (!injected_) {
    // A fresh socket drops whatever queued up while the bus was off.
    try {
      const int fd = openSocket();
      if (fd_ >= 0) ::close(fd_);
      fd_ = fd;
    } catch (const std::exception& e) {
      state_.last_error = std::string("bus-off recovery: ") + e.what();
      state_.bus_off_since = now();  // try again after another interval
      return;
    }
  }
  state_.bus = CanBusState::kErrorActive;
  ++state_.recoveries;
  state_.last_error = "recovered from bus-off";
}

bool SocketCanTransport::send(const CanFrame& frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ < 0 || state_.bus == CanBusState::kClosed) return false;
  updateRecovery();
  if (state_.bus == CanBusState::kBusOff) {
    ++state_.tx_errors;
    return false;
  }
  uint8_t record[16];
  toRecord(frame, record);
  ssize_t n;
  do {
    n = ::send(fd_, record, sizeof(record), MSG_DONTWAIT | MSG_NOSIGNAL);
  } while (n < 0 && errno == EINTR);
  if (n < 0 && errno == ENOTSOCK) n = ::write(fd_, record, sizeof(record));
  if (n != static_cast<ssize_t>(sizeof(record))) {
    ++state_.tx_errors;
    state_.last_error = std::string("send failed: ") + (n < 0 ? std::strerror(errno) : "short write");
    return false;
  }
  return true;
}

bool SocketCanTransport::receive(CanFrame& frame, double timeout_s) {
  const double deadline = steadySeconds() + std::max(0.0, timeout_s);
  while (true) {
    int fd;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (fd_ < 0 || state_.bus == CanBusState::kClosed) return false;
      updateRecovery();
      fd = fd_;
    }
    const double left = deadline - steadySeconds();
    pollfd p{fd, POLLIN, 0};
    const int ms = left > 0 ? static_cast<int>(std::ceil(left * 1000.0)) : 0;
    const int r = ::poll(&p, 1, ms);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    if (p.revents & (POLLERR | POLLNVAL)) return false;
    uint8_t record[32];
    double kernel_stamp = 0.0;  // CLOCK_REALTIME of arrival, when the kernel gives it
    ssize_t n = receiveRecord(fd, record, sizeof(record), kernel_stamp);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
      return false;
    }
    if (n == 0) {  // peer closed
      if (p.revents & POLLHUP) return false;
      continue;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (n != 16) {
      ++state_.malformed;
      state_.last_error = "malformed record of " + std::to_string(n) + " bytes (expected 16)";
      continue;
    }
    CanFrame f = fromRecord(record);
    f.stamp = now();
    if (kernel_stamp > 0) {
      // The frame's age by the kernel's stamp, moved onto our clock.
      timespec real{};
      clock_gettime(CLOCK_REALTIME, &real);
      const double age = static_cast<double>(real.tv_sec) + 1e-9 * static_cast<double>(real.tv_nsec) - kernel_stamp;
      f.stamp -= std::min(std::max(age, 0.0), kMaxFrameAgeS);
    }
    if (f.error) {
      state_.apply(f, now());
      if (!options_.deliver_error_frames) continue;
    }
    frame = f;
    return true;
  }
}

}  // namespace wheelchair_hw
