#include "wheelchair_hw/replay_lidar_driver.h"

#include <algorithm>
#include <chrono>

#include "wheelchair_hw/lcm_messages.h"
#include "wheelchair_hw/rplidar_protocol.h"

namespace wheelchair_hw {
namespace {

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

ReplayLogCursor::Options cursorOptions(const ReplayLidarDriver::Options& o) {
  ReplayLogCursor::Options c;
  c.log_path = o.log_path;
  c.channel = o.channel;
  c.realtime = o.realtime;
  c.speed = o.speed;
  return c;
}

RplidarScanBuilder::Options builderOptions(const ReplayLidarDriver::Options& o) {
  RplidarScanBuilder::Options b;
  b.mount = o.mount;
  b.beams = o.beams;
  b.angle_offset = o.angle_offset;
  return b;
}

// A request that starts a scan: SCAN, FORCE_SCAN or EXPRESS_SCAN.
bool isScanRequest(const std::vector<uint8_t>& b) {
  if (b.size() < 2 || b[0] != RplidarProtocol::kSync1) return false;
  return b[1] == RplidarProtocol::kScan || b[1] == RplidarProtocol::kForceScan ||
         b[1] == RplidarProtocol::kExpressScan;
}

}  // namespace

ReplayLidarDriver::ReplayLidarDriver(Options options)
    : options_(std::move(options)),
      cursor_(cursorOptions(options_)),
      decoder_(options_.decoder),
      builder_(builderOptions(options_)) {}

bool ReplayLidarDriver::open() {
  error_.clear();
  queue_.clear();
  last_stamp_ = 0.0;
  counters_ = Counters();
  decoder_ = RplidarDecoder(options_.decoder);
  open_ = cursor_.open();
  if (!open_) error_ = cursor_.error();
  return open_;
}

bool ReplayLidarDriver::start() {
  if (!open_ && !open()) return false;
  running_ = true;
  return true;
}

void ReplayLidarDriver::stop() { running_ = false; }

bool ReplayLidarDriver::step(double timeout_s) {
  LcmLogEvent ev;
  switch (cursor_.next(ev, timeout_s)) {
    case ReplayLogCursor::Result::kEvent:
      break;
    case ReplayLogCursor::Result::kError:
      error_ = cursor_.error();
      return false;
    default:
      return false;
  }
  LcmSerialChunk chunk;
  try {
    chunk = decodeLcmSerialChunk(ev.data.data(), ev.data.size());
  } catch (const LcmMessageError& e) {
    cursor_.fail(ev.offset, std::string("event ") + std::to_string(ev.eventnum) + " on " + ev.channel + ": " +
                                e.what());
    error_ = cursor_.error();
    return false;
  }
  if (chunk.direction == LcmDirection::kTx) {
    ++counters_.commands;
    if (options_.follow_commands && isScanRequest(chunk.bytes)) decoder_.expectDescriptor();
    return true;
  }
  ++counters_.chunks;
  decoder_.feed(chunk.bytes.data(), chunk.bytes.size(), lcmStampSeconds(chunk.stamp_ns), decoded_);
  for (RplidarRevolution& r : decoded_) queue_.push_back(std::move(r));
  decoded_.clear();
  return true;
}

bool ReplayLidarDriver::nextRevolution(Scan& scan, double timeout_s) {
  return nextRevolution(scan, timeout_s, nullptr);
}

bool ReplayLidarDriver::nextRevolution(Scan& scan, double timeout_s, RplidarRevolution* raw) {
  if (!running_) return false;
  const double deadline = steadyNow() + std::max(0.0, timeout_s);
  while (queue_.empty()) {
    if (!step(std::max(0.0, deadline - steadyNow()))) return false;
  }
  RplidarRevolution rev = std::move(queue_.front());
  queue_.pop_front();
  // The same scan time as RplidarDriver: the time since the last revolution.
  const double dt = rev.stamp - last_stamp_;
  const double period = options_.mount.rate_hz > 0.0 ? 1.0 / options_.mount.rate_hz : 0.1;
  builder_.build(rev, last_stamp_ > 0.0 && dt > 0.0 && dt < 1.0 ? dt : period, scan);
  last_stamp_ = rev.stamp;
  ++counters_.revolutions;
  if (raw) *raw = std::move(rev);
  return true;
}

LidarHealth ReplayLidarDriver::health() {
  LidarHealth h;
  if (!error_.empty()) {
    h.status = LidarHealth::Status::kError;
    h.error_code = -1;
  }
  return h;
}

LidarInfo ReplayLidarDriver::info() {
  LidarInfo i;
  i.model = "replay";
  i.firmware = options_.channel;
  i.hardware = options_.log_path;
  return i;
}

}  // namespace wheelchair_hw
