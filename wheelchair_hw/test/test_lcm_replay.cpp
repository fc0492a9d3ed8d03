#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <random>

#include "wheelchair_hw/can_base_driver.h"
#include "wheelchair_hw/lcm_log_writer.h"
#include "wheelchair_hw/lcm_messages.h"
#include "wheelchair_hw/replay_base_driver.h"
#include "wheelchair_hw/replay_lidar_driver.h"
#include "wheelchair_hw/rplidar_protocol.h"
#include "wheelchair_hw/rplidar_stream_encoder.h"
#include "wheelchair_hw/test_scratch_dir.h"

using namespace wheelchair_hw;

namespace {

struct Chunk {
  double stamp;
  std::vector<uint8_t> bytes;
};

// The device stream cut at random sizes, 1 ms per chunk.
std::vector<Chunk> chunked(const std::vector<uint8_t>& stream, uint32_t seed, double t0) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<size_t> size(1, 300);
  std::vector<Chunk> out;
  for (size_t pos = 0; pos < stream.size();) {
    const size_t n = std::min(size(rng), stream.size() - pos);
    out.push_back({t0 + 0.001 * static_cast<double>(out.size()),
                   std::vector<uint8_t>(stream.begin() + pos, stream.begin() + pos + n)});
    pos += n;
  }
  return out;
}

void writeSerial(LcmLogWriter& w, const std::string& channel, double stamp, LcmDirection dir,
                 const std::vector<uint8_t>& bytes) {
  LcmSerialChunk m;
  m.stamp_ns = lcmStampNs(stamp);
  m.direction = dir;
  m.bytes = bytes;
  const std::vector<uint8_t> msg = encodeLcmMessage(m);
  w.write(channel, static_cast<int64_t>(stamp * 1e6), msg.data(), msg.size());
}

void writeCan(LcmLogWriter& w, const std::string& channel, double stamp, LcmDirection dir, const CanFrame& f) {
  LcmCanFrame m;
  m.stamp_ns = lcmStampNs(stamp);
  m.direction = dir;
  m.frame = f;
  const std::vector<uint8_t> msg = encodeLcmMessage(m);
  w.write(channel, static_cast<int64_t>(stamp * 1e6), msg.data(), msg.size());
}

struct Decoded {
  std::vector<RplidarRevolution> revolutions;
  std::vector<Scan> scans;
};

// What the live driver computes from these chunks: decoder, then builder with
// the time since the last revolution as the scan time.
Decoded direct(const std::vector<Chunk>& chunks, const ReplayLidarDriver::Options& o) {
  RplidarDecoder decoder(o.decoder);
  RplidarScanBuilder::Options bo;
  bo.mount = o.mount;
  RplidarScanBuilder builder(bo);
  Decoded d;
  for (const Chunk& c : chunks) decoder.feed(c.bytes.data(), c.bytes.size(), c.stamp, d.revolutions);
  double last = 0.0;
  for (const RplidarRevolution& r : d.revolutions) {
    const double dt = r.stamp - last;
    d.scans.push_back(builder.build(r, last > 0.0 && dt > 0.0 && dt < 1.0 ? dt : 0.1));
    last = r.stamp;
  }
  return d;
}

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

void expectSameRevolutions(ReplayLidarDriver& replay, const Decoded& want) {
  ASSERT_GE(want.revolutions.size(), 3u);
  size_t n = 0;
  Scan scan;
  RplidarRevolution raw;
  while (replay.nextRevolution(scan, 1.0, &raw)) {
    ASSERT_LT(n, want.revolutions.size());
    const RplidarRevolution& w = want.revolutions[n];
    EXPECT_EQ(raw.stamp, w.stamp) << n;
    ASSERT_EQ(raw.samples.size(), w.samples.size()) << n;
    for (size_t i = 0; i < w.samples.size(); ++i) {
      EXPECT_EQ(std::memcmp(&raw.samples[i].angle_deg, &w.samples[i].angle_deg, sizeof(float)), 0);
      EXPECT_EQ(std::memcmp(&raw.samples[i].distance_mm, &w.samples[i].distance_mm, sizeof(float)), 0);
      EXPECT_EQ(raw.samples[i].quality, w.samples[i].quality);
    }
    EXPECT_EQ(scan.stamp, want.scans[n].stamp);
    EXPECT_EQ(scan.scan_time, want.scans[n].scan_time);
    EXPECT_EQ(scan.angle_min, want.scans[n].angle_min);
    EXPECT_TRUE(sameBits(scan.ranges, want.scans[n].ranges)) << "revolution " << n;
    ++n;
  }
  EXPECT_EQ(n, want.revolutions.size());
  EXPECT_TRUE(replay.finished());
  EXPECT_TRUE(replay.lastError().empty()) << replay.lastError();
}

// A log of one LiDAR (scan request, then the stream), another LiDAR's
// stream and CAN traffic interleaved; the LiDAR's chunks in `chunks`.
std::string lidarLog(RplidarFormat format, std::vector<Chunk>& chunks, uint32_t seed) {
  const std::string path = wheelchair_hw::testing::scratchDir() + "/lidar.lcmlog";
  const std::vector<uint8_t> stream = RplidarStreamEncoder::synthetic(format, 6, 720, true);
  chunks = chunked(stream, seed, 1000.0);
  const std::vector<Chunk> other = chunked(RplidarStreamEncoder::synthetic(format, 2, 360, true, [](double) {
                                             return 1234.0;
                                           }),
                                           seed + 1, 1000.0);
  LcmLogWriter w(path);
  writeSerial(w, "HW_SERIAL_front", 999.9, LcmDirection::kTx, RplidarProtocol::getHealth());
  writeSerial(w, "HW_SERIAL_front", 999.95, LcmDirection::kTx,
              format == RplidarFormat::kStandard ? RplidarProtocol::scan() : RplidarProtocol::expressScan(0));
  CanFrame f;
  f.id = 0x181;
  f.dlc = 4;
  for (size_t i = 0; i < chunks.size(); ++i) {
    writeSerial(w, "HW_SERIAL_front", chunks[i].stamp, LcmDirection::kRx, chunks[i].bytes);
    if (i < other.size()) writeSerial(w, "HW_SERIAL_rear", other[i].stamp, LcmDirection::kRx, other[i].bytes);
    if (i % 3 == 0) writeCan(w, "HW_CAN_can0", chunks[i].stamp, LcmDirection::kRx, f);
  }
  return path;
}

ReplayLidarDriver::Options lidarOptions(const std::string& path) {
  ReplayLidarDriver::Options o;
  o.log_path = path;
  o.channel = "HW_SERIAL_front";
  o.mount.fov = 2 * M_PI;
  o.mount.beams = 720;
  return o;
}

}  // namespace

TEST(ReplayLidarDriver, DeliversExactlyWhatTheDecoderGivesOnTheSameBytes) {
  for (RplidarFormat format : {RplidarFormat::kStandard, RplidarFormat::kDense, RplidarFormat::kUltra}) {
    SCOPED_TRACE(static_cast<int>(format));
    std::vector<Chunk> chunks;
    const std::string path = lidarLog(format, chunks, 7 + static_cast<uint32_t>(format));
    const ReplayLidarDriver::Options o = lidarOptions(path);
    std::vector<Chunk> stamped = chunks;  // as recorded: to the nanosecond
    for (Chunk& c : stamped) c.stamp = lcmStampSeconds(lcmStampNs(c.stamp));
    const Decoded want = direct(stamped, o);
    EXPECT_EQ(want.revolutions.size(), 6u);
    ReplayLidarDriver replay(o);
    ASSERT_TRUE(replay.open()) << replay.lastError();
    ASSERT_TRUE(replay.start());
    expectSameRevolutions(replay, want);
    EXPECT_EQ(replay.counters().commands, 2u);
    EXPECT_EQ(replay.health().status, LidarHealth::Status::kGood);
    EXPECT_EQ(replay.info().model, "replay");
  }
}

TEST(ReplayLidarDriver, RealTimePacingFollowsTheRecordedStamps) {
  const std::string path = wheelchair_hw::testing::scratchDir() + "/paced.lcmlog";
  const std::vector<uint8_t> stream = RplidarStreamEncoder::synthetic(RplidarFormat::kStandard, 3, 360, true);
  std::vector<Chunk> chunks = chunked(stream, 3, 50.0);
  // Spread over 0.2 s.
  for (size_t i = 0; i < chunks.size(); ++i) chunks[i].stamp = 50.0 + 0.2 * i / chunks.size();
  {
    LcmLogWriter w(path);
    for (const Chunk& c : chunks) writeSerial(w, "HW_SERIAL_front", c.stamp, LcmDirection::kRx, c.bytes);
  }
  ReplayLidarDriver::Options o = lidarOptions(path);
  o.realtime = true;
  ReplayLidarDriver replay(o);
  ASSERT_TRUE(replay.start());
  const auto t0 = std::chrono::steady_clock::now();
  Scan scan;
  int n = 0;
  int timeouts = 0;
  while (!replay.finished()) {
    if (replay.nextRevolution(scan, 0.02))
      ++n;
    else
      ++timeouts;
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(n, 3);
  EXPECT_GT(timeouts, 0);
  EXPECT_GT(elapsed, 0.15);
  EXPECT_LT(elapsed, 2.0);
}

TEST(ReplayLidarDriver, BadLogsAreReportedWithFileAndOffset) {
  // Missing file.
  ReplayLidarDriver::Options o = lidarOptions("/nonexistent/drive.lcmlog");
  ReplayLidarDriver missing(o);
  EXPECT_FALSE(missing.open());
  EXPECT_NE(missing.lastError().find("/nonexistent/drive.lcmlog"), std::string::npos) << missing.lastError();
  Scan scan;
  EXPECT_FALSE(missing.nextRevolution(scan, 0.01));

  // Truncated in the middle: the revolutions before the cut, then the error.
  std::vector<Chunk> chunks;
  const std::string path = lidarLog(RplidarFormat::kStandard, chunks, 11);
  const uint64_t size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size / 2 + 3);
  ReplayLidarDriver cut(lidarOptions(path));
  ASSERT_TRUE(cut.start());
  int n = 0;
  while (cut.nextRevolution(scan, 0.1)) ++n;
  EXPECT_GT(n, 0);
  EXPECT_LT(n, 6);
  EXPECT_TRUE(cut.finished());
  EXPECT_NE(cut.lastError().find(path), std::string::npos) << cut.lastError();
  EXPECT_NE(cut.lastError().find("truncated"), std::string::npos) << cut.lastError();
  EXPECT_NE(cut.lastError().find("byte "), std::string::npos) << cut.lastError();
  EXPECT_EQ(cut.health().status, LidarHealth::Status::kError);

  // A valid LCM event whose message is not ours (unknown version).
  const std::string bad = wheelchair_hw::testing::scratchDir() + "/badmsg.lcmlog";
  {
    LcmLogWriter w(bad);
    writeSerial(w, "HW_SERIAL_front", 1.0, LcmDirection::kRx, {1, 2, 3});
    std::vector<uint8_t> msg = encodeLcmMessage(LcmSerialChunk{});
    msg[1] = 9;
    w.write("HW_SERIAL_front", 2, msg.data(), msg.size());
  }
  ReplayLidarDriver badmsg(lidarOptions(bad));
  ASSERT_TRUE(badmsg.start());
  EXPECT_FALSE(badmsg.nextRevolution(scan, 0.1));
  const std::string e = badmsg.lastError();
  EXPECT_NE(e.find(bad), std::string::npos) << e;
  EXPECT_NE(e.find("byte " + std::to_string(28 + 15 + 18)), std::string::npos) << e;  // the second event
  EXPECT_NE(e.find("unknown version 9"), std::string::npos) << e;
  EXPECT_NE(e.find("byte 1 of the message"), std::string::npos) << e;
}

namespace {

// Frames from the recorded drive, straight into a CanBaseDriver.
class QueueTransport : public CanTransport {
 public:
  explicit QueueTransport(std::deque<std::pair<CanFrame, double>> frames) : frames_(std::move(frames)) {}
  void open() override { open_ = true; }
  void close() override { open_ = false; }
  bool isOpen() const override { return open_; }
  bool send(const CanFrame&) override { return true; }
  bool receive(CanFrame& f, double) override {
    if (frames_.empty()) return false;
    f = frames_.front().first;
    stamp = frames_.front().second;
    frames_.pop_front();
    return true;
  }
  CanErrorState errorState() const override { return {}; }
  double stamp = 0.0;

 private:
  bool open_ = false;
  std::deque<std::pair<CanFrame, double>> frames_;
};

}  // namespace

TEST(ReplayBaseDriver, GivesTheSameWheelStatesAsTheLiveDecoding) {
  const SignalMap map = SignalMap::load(CAN_SIGNALS_YAML);
  const std::string path = wheelchair_hw::testing::scratchDir() + "/base.lcmlog";
  std::deque<std::pair<CanFrame, double>> rx;
  {
    LcmLogWriter w(path);
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> step(0, 60);
    int64_t left = 2147483000, right = -100;  // the left counter wraps
    for (int k = 0; k < 200; ++k) {
      const double t = 20.0 + 0.01 * k;
      left += step(rng);
      right -= step(rng);
      const int32_t l32 = static_cast<int32_t>(static_cast<uint32_t>(left));
      const int32_t r32 = static_cast<int32_t>(static_cast<uint32_t>(right));
      std::vector<CanFrame> frames = map.encode({{"left_encoder_ticks", l32}, {"left_wheel_velocity", 0.001 * k}});
      for (const CanFrame& f : map.encode({{"right_encoder_ticks", r32}, {"right_wheel_velocity", -0.002 * k}}))
        frames.push_back(f);
      if (k % 7 == 3) std::swap(frames.front(), frames.back());  // out of order now and then
      for (size_t i = 0; i < frames.size(); ++i) {
        const double ft = lcmStampSeconds(lcmStampNs(t + 0.001 * i));
        writeCan(w, "HW_CAN_can0", t + 0.001 * i, LcmDirection::kRx, frames[i]);
        rx.push_back({frames[i], ft});
      }
      for (const CanFrame& c : map.encode({{"left_wheel_velocity_command", 0.5}, {"right_wheel_velocity_command", 0.5}}))
        writeCan(w, "HW_CAN_can0", t + 0.005, LcmDirection::kTx, c);
      if (k % 10 == 0) {
        CanFrame other;
        other.id = 0x700;  // not in the map
        other.dlc = 1;
        writeCan(w, "HW_CAN_can0", t + 0.006, LcmDirection::kRx, other);
        rx.push_back({other, lcmStampSeconds(lcmStampNs(t + 0.006))});
        writeCan(w, "HW_CAN_can1", t, LcmDirection::kRx, frames[0]);  // another bus
      }
    }
  }
  // The live path.
  auto q = std::make_unique<QueueTransport>(rx);
  QueueTransport* qp = q.get();
  CanBaseDriver::Options live_options;
  live_options.clock = [qp] { return qp->stamp; };
  CanBaseDriver live(std::move(q), map, live_options);
  ASSERT_TRUE(live.open()) << live.lastError();
  std::vector<WheelState> want;
  WheelState s;
  while (live.read(s, 0.05)) want.push_back(s);
  ASSERT_GE(want.size(), 150u);

  ReplayBaseDriver::Options o;
  o.log_path = path;
  ReplayBaseDriver replay(map, o);
  ASSERT_TRUE(replay.open()) << replay.lastError();
  std::vector<WheelState> got;
  while (replay.read(s, 0.05)) got.push_back(s);
  EXPECT_TRUE(replay.finished());
  EXPECT_TRUE(replay.lastError().empty()) << replay.lastError();
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(got[i].stamp, want[i].stamp) << i;
    EXPECT_EQ(got[i].left_ticks, want[i].left_ticks) << i;
    EXPECT_EQ(got[i].right_ticks, want[i].right_ticks) << i;
    EXPECT_EQ(got[i].left_velocity, want[i].left_velocity) << i;
    EXPECT_EQ(got[i].right_velocity, want[i].right_velocity) << i;
    EXPECT_EQ(got[i].has_ticks, want[i].has_ticks) << i;
    EXPECT_EQ(got[i].has_velocities, want[i].has_velocities) << i;
  }
  EXPECT_GT(want.back().left_ticks, int64_t{2147483647});  // unwrapped past the 32-bit counter
  EXPECT_EQ(replay.transport().recordedTxFrames(), 200u);
  EXPECT_TRUE(replay.write({0.1, 0.1}));
  EXPECT_EQ(replay.transport().framesSent(), 1u);
}

TEST(ReplayBaseDriver, BadLogsAreReportedWithFileAndOffset) {
  const SignalMap map = SignalMap::load(CAN_SIGNALS_YAML);
  ReplayBaseDriver::Options o;
  o.log_path = "/nonexistent/base.lcmlog";
  ReplayBaseDriver missing(map, o);
  EXPECT_FALSE(missing.open());
  EXPECT_NE(missing.lastError().find("/nonexistent/base.lcmlog"), std::string::npos) << missing.lastError();

  const std::string path = wheelchair_hw::testing::scratchDir() + "/garbage.lcmlog";
  {
    LcmLogWriter w(path);
    for (int k = 0; k < 10; ++k) {
      for (const CanFrame& f : map.encode({{"left_encoder_ticks", k}, {"right_encoder_ticks", k}}))
        writeCan(w, "HW_CAN_can0", k, LcmDirection::kRx, f);
    }
  }
  // Overwrite the 6th event's magic.
  const uint64_t event = 28 + 11 + 22;  // header, channel, message of 6 data bytes
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(5 * event));
    f.put('x');
  }
  o.log_path = path;
  ReplayBaseDriver replay(map, o);
  ASSERT_TRUE(replay.open()) << replay.lastError();
  WheelState s;
  int n = 0;
  while (replay.read(s, 0.05)) ++n;
  EXPECT_GE(n, 1);
  EXPECT_NE(replay.lastError().find(path), std::string::npos) << replay.lastError();
  EXPECT_NE(replay.lastError().find("byte " + std::to_string(5 * event)), std::string::npos) << replay.lastError();
}
