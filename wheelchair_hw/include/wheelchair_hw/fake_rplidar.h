#pragma once

// A fake RPLidar on a pseudo-terminal, for the driver tests and the latency
// benchmark: a thread on the master side answers the commands (GET_INFO,
// GET_HEALTH, GET_LIDAR_CONF, SCAN, EXPRESS_SCAN, RESET, motor PWM) and
// streams revolutions of a 4 x 6 m room in the mode asked for.

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "wheelchair_hw/rplidar_protocol.h"
#include "wheelchair_hw/rplidar_stream_encoder.h"

namespace wheelchair_hw {
namespace fake_rplidar {

using Bytes = std::vector<uint8_t>;
using P = RplidarProtocol;
using Clock = std::chrono::steady_clock;

inline double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The room the fake sees: 2 m in front and behind, 3 m to the sides.
inline double roomMm(double a_deg) {
  const double r = a_deg * M_PI / 180.0;
  const double c = std::abs(std::cos(r)), s = std::abs(std::sin(r));
  return std::min(c > 1e-6 ? 2000.0 / c : 1e9, s > 1e-6 ? 3000.0 / s : 1e9);
}

// Ultra samples are measured behind their raw angle by a distance-dependent
// offset (deg); the fake finds the distance at the true angle by iteration.
inline double ultraOffset(double d_mm) {
  const int q2 = static_cast<int>(d_mm * 4);
  if (q2 < 200) return 7.5;
  const int k2 = 98361 / q2;
  return (8.0 * M_PI / 180.0 - (k2 * 64 + (k2 * k2 * k2) / 98304) / 65536.0) * 180.0 / M_PI;
}

inline int ultraRoomMm(double raw_deg) {
  double d = roomMm(raw_deg - 7.5);
  for (int i = 0; i < 3; ++i) d = roomMm(raw_deg - ultraOffset(d));
  return static_cast<int>(d);
}

class FakeRplidar {
 public:
  struct Options {
    int samples_per_revolution = 360;
    double revolutions_per_s = 20.0;
    bool health_error = false;  // until a RESET
    int typical_mode = 2;       // 0 standard, 1 express, 2 ultra (boost), 3 dense
    // Called (on the fake's thread) right after the write that lets a decoder
    // close a revolution (the one holding the first sample of the next
    // revolution for standard nodes, or the capsule after it: capsules are
    // decoded with the next capsule's start angle), with Clock's time in
    // seconds taken just before that write.
    std::function<void(double)> on_revolution_closed;
  };

  explicit FakeRplidar(const Options& o) : o_(o), health_error_(o.health_error) {
    char name[256];
    if (::openpty(&master_, &slave_, name, nullptr, nullptr) != 0) std::abort();
    path_ = name;
    termios t{};
    ::tcgetattr(slave_, &t);
    ::cfmakeraw(&t);
    ::tcsetattr(slave_, TCSANOW, &t);
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
    thread_ = std::thread([this] { run(); });
  }
  ~FakeRplidar() { unplug(); }

  // Closes the pty, as pulling the USB cable does.
  void unplug() {
    quit_ = true;
    if (thread_.joinable()) thread_.join();
    if (master_ >= 0) ::close(master_);
    if (slave_ >= 0) ::close(slave_);
    master_ = slave_ = -1;
  }

  const std::string& path() const { return path_; }
  void mute(bool m) { mute_ = m; }
  int count(uint8_t cmd) {
    std::lock_guard<std::mutex> lock(mutex_);
    int n = 0;
    for (uint8_t c : commands_) n += c == cmd;
    return n;
  }
  int pwm() const { return pwm_; }

 private:
  void send(const Bytes& b) {
    size_t done = 0;
    const auto t0 = Clock::now();
    while (done < b.size() && since(t0) < 0.2) {
      const ssize_t n = ::write(master_, b.data() + done, b.size() - done);
      if (n > 0) done += static_cast<size_t>(n);
      else std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  void answer(uint8_t type, const Bytes& payload) {
    Bytes b = P::descriptor(static_cast<uint32_t>(payload.size()), 0, type);
    b.insert(b.end(), payload.begin(), payload.end());
    send(b);
  }
  static Bytes u32(uint32_t v) {
    return {uint8_t(v), uint8_t(v >> 8), uint8_t(v >> 16), uint8_t(v >> 24)};
  }

  void command(uint8_t cmd, const Bytes& payload) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      commands_.push_back(cmd);
    }
    static const uint8_t kModeAnswer[] = {0x81, 0x82, 0x84, 0x85};
    static const RplidarFormat kModeFormat[] = {RplidarFormat::kStandard, RplidarFormat::kExpress,
                                                RplidarFormat::kUltra, RplidarFormat::kDense};
    switch (cmd) {
      case P::kStop: scanning_ = false; break;
      case P::kReset: {
        scanning_ = false;
        health_error_ = false;
        const std::string banner = "RP LIDAR System.\r\nFirmware Ver 1.29\r\n";
        send(Bytes(banner.begin(), banner.end()));
        break;
      }
      case P::kGetInfo: {
        Bytes p = {0x28, 29, 1, 7};
        for (int i = 0; i < 16; ++i) p.push_back(uint8_t(i));
        answer(P::kAnsDevInfo, p);
        break;
      }
      case P::kGetHealth:
        answer(P::kAnsDevHealth, health_error_ ? Bytes{2, 0x05, 0x80} : Bytes{0, 0, 0});
        break;
      case P::kGetLidarConf: {
        if (payload.size() < 4) break;
        const uint32_t type = payload[0] | payload[1] << 8 | payload[2] << 16 | payload[3] << 24;
        const int mode = payload.size() >= 6 ? (payload[4] | payload[5] << 8) : 0;
        Bytes p = u32(type);
        Bytes v;
        if (type == P::kConfScanModeCount) v = {4, 0};
        else if (type == P::kConfTypicalMode) v = {uint8_t(o_.typical_mode), 0};
        else if (type == P::kConfAnswerType) v = {kModeAnswer[mode & 3]};
        else if (type == P::kConfUsPerSample) v = u32(static_cast<uint32_t>(256e6 / (o_.samples_per_revolution * o_.revolutions_per_s)));
        else if (type == P::kConfMaxDistance) v = u32(25 * 256);
        else if (type == P::kConfModeName) {
          const char* names[] = {"Standard", "Express", "Boost", "Dense"};
          v.assign(names[mode & 3], names[mode & 3] + std::strlen(names[mode & 3]) + 1);
        }
        p.insert(p.end(), v.begin(), v.end());
        answer(P::kAnsLidarConf, p);
        break;
      }
      case P::kScan:
      case P::kExpressScan: {
        if (health_error_) break;  // a device in error does not scan
        format_ = cmd == P::kScan ? RplidarFormat::kStandard
                  : payload.empty() || payload[0] == 0 ? RplidarFormat::kExpress
                                                       : kModeFormat[payload[0] & 3];
        const RplidarDescriptor d = P::scanDescriptor(format_);
        send(P::descriptor(d.length, d.send_mode, d.data_type));
        scanning_ = true;
        first_ = true;
        start_ = Clock::now();
        sent_samples_ = 0;
        break;
      }
      case P::kSetMotorPwm:
        if (payload.size() >= 2) pwm_ = payload[0] | payload[1] << 8;
        break;
      default: break;
    }
  }

  void parse() {
    while (in_.size() >= 2) {
      if (in_[0] != 0xA5) {
        in_.erase(in_.begin());
        continue;
      }
      const uint8_t cmd = in_[1];
      Bytes payload;
      size_t used = 2;
      if (cmd & 0x80) {
        if (in_.size() < 3 || in_.size() < size_t(4 + in_[2])) return;
        payload.assign(in_.begin() + 3, in_.begin() + 3 + in_[2]);
        used = 4 + in_[2];
      }
      in_.erase(in_.begin(), in_.begin() + static_cast<std::ptrdiff_t>(used));
      command(cmd, payload);
    }
  }

  void stream() {
    const int n = o_.samples_per_revolution;
    const int m = RplidarStreamEncoder::samplesPerPacket(format_);
    const long due = static_cast<long>(since(start_) * n * o_.revolutions_per_s);
    Bytes out;
    bool closes_revolution = false;
    const double step = 360.0 / n;
    while (sent_samples_ + m <= due) {
      const long i = sent_samples_;
      const double a0 = std::fmod(i * step, 360.0);
      if (format_ == RplidarFormat::kStandard) {
        RplidarStreamEncoder::node(out, a0, roomMm(a0), 20, i % n == 0);
      } else if (format_ == RplidarFormat::kExpress) {
        uint16_t d[32];
        double t[32] = {};
        for (int j = 0; j < 32; ++j) d[j] = uint16_t(roomMm(a0 + j * step));
        RplidarStreamEncoder::expressCapsule(out, a0, first_, d, t);
      } else if (format_ == RplidarFormat::kDense) {
        uint16_t d[40];
        for (int j = 0; j < 40; ++j) d[j] = uint16_t(roomMm(a0 + j * step));
        RplidarStreamEncoder::denseCapsule(out, a0, first_, d);
      } else {
        int d[96];
        for (int j = 0; j < 96; ++j) d[j] = ultraRoomMm(a0 + j * step);
        RplidarStreamEncoder::ultraCapsule(out, a0, first_, d, ultraRoomMm(a0 + 96 * step));
      }
      first_ = false;
      const bool boundary = (i % n == 0) || ((i + m - 1) / n != i / n);
      if (format_ == RplidarFormat::kStandard) {
        closes_revolution = closes_revolution || boundary;
      } else {
        closes_revolution = closes_revolution || boundary_pending_;
        boundary_pending_ = boundary;
      }
      sent_samples_ += m;
    }
    if (!out.empty() && !mute_) {
      // Stamped before the write: the reader may publish the scan before
      // send() returns here (a latency measured from it errs long, by the write).
      const double written = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
      send(out);
      if (closes_revolution && o_.on_revolution_closed) o_.on_revolution_closed(written);
    }
  }

  void run() {
    uint8_t buf[256];
    while (!quit_) {
      pollfd p{master_, POLLIN, 0};
      ::poll(&p, 1, 2);
      if (p.revents & POLLIN) {
        const ssize_t n = ::read(master_, buf, sizeof buf);
        if (n > 0) in_.insert(in_.end(), buf, buf + n);
        parse();
      }
      if (scanning_) stream();
    }
  }

  Options o_;
  int master_ = -1, slave_ = -1;
  std::string path_;
  std::thread thread_;
  std::atomic<bool> quit_{false}, mute_{false};
  std::atomic<bool> health_error_;
  std::atomic<int> pwm_{-1};
  std::mutex mutex_;
  std::vector<uint8_t> commands_;
  Bytes in_;
  bool scanning_ = false, first_ = false;
  bool boundary_pending_ = false;  // the last capsule held a revolution's first sample
  RplidarFormat format_ = RplidarFormat::kStandard;
  Clock::time_point start_;
  long sent_samples_ = 0;
};

}  // namespace fake_rplidar

using fake_rplidar::FakeRplidar;
using fake_rplidar::roomMm;

}  // namespace wheelchair_hw
