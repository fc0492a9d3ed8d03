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

#include "wheelchair_hw/fake_rplidar.h"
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
