// RplidarDriver against a fake device on a pseudo-terminal: a thread on the
// master side answers the commands and streams revolutions.

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <thread>

#include "wheelchair_hw/rplidar_driver.h"
#include "wheelchair_hw/rplidar_stream_encoder.h"
#include "wheelchair_hw/test_scratch_dir.h"

using namespace wheelchair_hw;
using Bytes = std::vector<uint8_t>;
using P = RplidarProtocol;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The room the fake sees: 2 m in front and behind, 3 m to the sides.
double roomMm(double a_deg) {
  const double r = a_deg * M_PI / 180.0;
  const double c = std::abs(std::cos(r)), s = std::abs(std::sin(r));
  return std::min(c > 1e-6 ? 2000.0 / c : 1e9, s > 1e-6 ? 3000.0 / s : 1e9);
}

// Ultra samples are measured behind their raw angle by a distance-dependent
// offset (deg); the fake finds the distance at the true angle by iteration.
double ultraOffset(double d_mm) {
  const int q2 = static_cast<int>(d_mm * 4);
  if (q2 < 200) return 7.5;
  const int k2 = 98361 / q2;
  return (8.0 * M_PI / 180.0 - (k2 * 64 + (k2 * k2 * k2) / 98304) / 65536.0) * 180.0 / M_PI;
}

int ultraRoomMm(double raw_deg) {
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
      sent_samples_ += m;
    }
    if (!out.empty() && !mute_) send(out);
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
  RplidarFormat format_ = RplidarFormat::kStandard;
  Clock::time_point start_;
  long sent_samples_ = 0;
};

RplidarDriver::Options driverOptions(const std::string& device) {
  RplidarDriver::Options o;
  o.device = device;
  o.model = "A2M8";
  o.motor = "pwm";
  o.mount.name = "front";
  o.mount.fov = 2 * M_PI;
  o.mount.beams = 360;
  o.reset_wait_s = 0.05;
  o.stop_wait_s = 0.005;
  return o;
}

// Most beams of a scan match the room (REP-103: +90° CCW is the device's 270°).
void expectRoom(const Scan& scan) {
  ASSERT_EQ(scan.ranges.size(), 360u);
  int good = 0, finite = 0;
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    if (!std::isfinite(scan.ranges[i])) continue;
    ++finite;
    const double ccw = scan.angle_min + i * scan.angle_increment;
    good += std::abs(scan.ranges[i] - roomMm(-ccw * 180.0 / M_PI) / 1000.0) < 0.05;
  }
  EXPECT_GT(finite, 300);
  EXPECT_GT(good, 0.9 * finite);
}

}  // namespace

TEST(RplidarDriver, BaudByModel) {
  EXPECT_EQ(RplidarDriver::baudForModel("A1M8"), 115200);
  EXPECT_EQ(RplidarDriver::baudForModel("A2M8"), 115200);
  EXPECT_EQ(RplidarDriver::baudForModel("A2M7"), 256000);
  EXPECT_EQ(RplidarDriver::baudForModel("A3M1"), 256000);
  EXPECT_EQ(RplidarDriver::baudForModel("X9"), 0);
}

TEST(RplidarDriver, MissingDeviceFailsWithItsName) {
  RplidarDriver d(driverOptions("/nonexistent/ttyRPLIDAR"));
  EXPECT_FALSE(d.open());
  EXPECT_NE(d.lastError().find("/nonexistent/ttyRPLIDAR"), std::string::npos) << d.lastError();
}

TEST(RplidarDriver, InfoHealthAndStandardScan) {
  FakeRplidar fake({});
  RplidarDriver::Options o = driverOptions(fake.path());
  o.scan_mode = "standard";
  RplidarDriver d(o);
  ASSERT_TRUE(d.open()) << d.lastError();
  EXPECT_EQ(d.info().model, "A2M8");
  EXPECT_EQ(d.info().firmware, "1.29");
  EXPECT_EQ(d.health().status, LidarHealth::Status::kGood);
  ASSERT_TRUE(d.start()) << d.lastError();
  EXPECT_EQ(d.format(), RplidarFormat::kStandard);
  Scan scan;
  RplidarRevolution raw;
  ASSERT_TRUE(d.nextRevolution(scan, 2.0, &raw)) << d.lastError();
  ASSERT_TRUE(d.nextRevolution(scan, 1.0, &raw));
  EXPECT_EQ(raw.samples.size(), 360u);
  EXPECT_EQ(scan.mount.name, "front");
  const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  EXPECT_NEAR(scan.stamp, now, 0.5);
  EXPECT_NEAR(scan.scan_time, 0.05, 0.03);
  expectRoom(scan);
  EXPECT_EQ(fake.pwm(), 660);
  d.stop();
  for (int i = 0; i < 100 && fake.pwm() != 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(fake.pwm(), 0);
  EXPECT_GE(d.counters().revolutions, 2u);
}

TEST(RplidarDriver, AutoUsesTheTypicalModeAndExplicitModes) {
  const std::pair<int, RplidarFormat> cases[] = {{2, RplidarFormat::kUltra},
                                                 {3, RplidarFormat::kDense},
                                                 {1, RplidarFormat::kExpress}};
  for (const auto& c : cases) {
    FakeRplidar::Options fo;
    fo.typical_mode = c.first;
    fo.samples_per_revolution = 1600;
    fo.revolutions_per_s = 10.0;
    FakeRplidar fake(fo);
    RplidarDriver d(driverOptions(fake.path()));
    ASSERT_TRUE(d.start()) << d.lastError();
    EXPECT_EQ(d.format(), c.second);
    ASSERT_EQ(d.scanModes().size(), 4u);
    EXPECT_EQ(d.scanModes()[2].name, "Boost");
    EXPECT_NEAR(d.scanModes()[0].us_per_sample, 62.5, 0.01);
    Scan scan;
    ASSERT_TRUE(d.nextRevolution(scan, 2.0)) << d.lastError();
    expectRoom(scan);
    d.stop();
  }
  FakeRplidar fake({});
  RplidarDriver::Options o = driverOptions(fake.path());
  o.scan_mode = "dense";
  RplidarDriver d(o);
  ASSERT_TRUE(d.start()) << d.lastError();
  EXPECT_EQ(d.format(), RplidarFormat::kDense);
}

TEST(RplidarDriver, HealthErrorResetsTheDevice) {
  FakeRplidar::Options fo;
  fo.health_error = true;
  FakeRplidar fake(fo);
  RplidarDriver::Options o = driverOptions(fake.path());
  o.scan_mode = "standard";
  RplidarDriver d(o);
  ASSERT_TRUE(d.open()) << d.lastError();
  EXPECT_EQ(fake.count(P::kReset), 1);
  EXPECT_EQ(d.counters().resets, 1u);
  EXPECT_EQ(d.health().status, LidarHealth::Status::kGood);
  ASSERT_TRUE(d.start());
  Scan scan;
  EXPECT_TRUE(d.nextRevolution(scan, 2.0));
}

TEST(RplidarDriver, StalledStreamRestartsScanning) {
  FakeRplidar fake({});
  RplidarDriver::Options o = driverOptions(fake.path());
  o.scan_mode = "standard";
  o.stall_timeout_s = 0.3;
  RplidarDriver d(o);
  ASSERT_TRUE(d.start()) << d.lastError();
  Scan scan;
  ASSERT_TRUE(d.nextRevolution(scan, 2.0));
  fake.mute(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  fake.mute(false);
  while (d.nextRevolution(scan, 0.0)) {
  }
  ASSERT_TRUE(d.nextRevolution(scan, 2.0));
  EXPECT_GE(d.counters().restarts, 1u);
  EXPECT_GE(fake.count(P::kScan), 2);
}

// Unplug and replug: the driver opens a symlink (like a udev rule's
// /dev/ttyRPLIDAR); the pty behind it disappears and a new one takes its place.
TEST(RplidarDriver, ReconnectsAfterUnplug) {
  namespace fs = std::filesystem;
  const std::string link = wheelchair_hw::testing::scratchDir() + "/ttyRPLIDAR";
  auto fake = std::make_unique<FakeRplidar>(FakeRplidar::Options{});
  fs::create_symlink(fake->path(), link);
  RplidarDriver::Options o = driverOptions(link);
  o.scan_mode = "standard";
  RplidarDriver d(o);
  ASSERT_TRUE(d.start()) << d.lastError();
  Scan scan;
  ASSERT_TRUE(d.nextRevolution(scan, 2.0));

  fake->unplug();
  fs::remove(link);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  while (d.nextRevolution(scan, 0.0)) {
  }
  EXPECT_GE(d.counters().disconnects, 1u);

  fake = std::make_unique<FakeRplidar>(FakeRplidar::Options{});
  fs::create_symlink(fake->path(), link);
  const auto replug = Clock::now();
  ASSERT_TRUE(d.nextRevolution(scan, 3.0)) << d.lastError();
  const double resumed = since(replug);
  EXPECT_LT(resumed, 2.0);
  EXPECT_GE(d.counters().reconnects, 1u);
  expectRoom(scan);
  std::printf("scanning resumed %.3f s after the replug\n", resumed);
  d.stop();
}

TEST(RplidarDriver, TrafficTapSeesEveryByteSoTheScanCanBeReplayed) {
  FakeRplidar fake({});
  RplidarDriver::Options o = driverOptions(fake.path());
  o.scan_mode = "standard";
  std::mutex mutex;
  std::vector<uint8_t> received, sent;
  o.traffic = [&](bool transmit, const uint8_t* data, size_t size, double) {
    std::lock_guard<std::mutex> lock(mutex);
    (transmit ? sent : received).insert((transmit ? sent : received).end(), data, data + size);
  };
  RplidarDriver d(o);
  ASSERT_TRUE(d.open()) << d.lastError();
  ASSERT_TRUE(d.start()) << d.lastError();
  Scan scan;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(d.nextRevolution(scan, 2.0)) << d.lastError();
  d.stop();
  std::lock_guard<std::mutex> lock(mutex);
  // The scan request went out, and the bytes that came in decode to revolutions again.
  const std::vector<uint8_t> request = RplidarProtocol::scan();
  EXPECT_NE(std::search(sent.begin(), sent.end(), request.begin(), request.end()), sent.end());
  RplidarDecoder decoder;
  decoder.reset(RplidarFormat::kStandard);
  std::vector<RplidarRevolution> revolutions;
  decoder.feed(received.data(), received.size(), 0.0, revolutions);
  EXPECT_GE(revolutions.size(), 2u);
}
