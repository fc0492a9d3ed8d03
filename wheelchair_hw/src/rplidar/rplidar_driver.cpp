#include "wheelchair_hw/rplidar_driver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "wheelchair_hw/rplidar_protocol.h"

namespace wheelchair_hw {
namespace {

using SteadyClock = std::chrono::steady_clock;

double steadyNow() {
  return std::chrono::duration<double>(SteadyClock::now().time_since_epoch()).count();
}

void sleepFor(double s) {
  if (s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(s));
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

RplidarScanBuilder::Options builderOptions(const RplidarDriver::Options& o) {
  RplidarScanBuilder::Options b;
  b.mount = o.mount;
  b.beams = o.beams;
  b.angle_offset = o.angle_offset;
  return b;
}

}  // namespace

int RplidarDriver::baudForModel(const std::string& model) {
  if (startsWith(model, "A1") || startsWith(model, "A2M8") || startsWith(model, "A2M4") ||
      startsWith(model, "A2M6"))
    return 115200;
  if (startsWith(model, "A2M7") || startsWith(model, "A2M12") || startsWith(model, "A3") ||
      startsWith(model, "S1"))
    return 256000;
  return 0;
}

RplidarDriver::RplidarDriver(const Options& options)
    : options_(options), builder_(builderOptions(options)) {
  if (!options_.clock) {
    options_.clock = [] {
      return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
          .count();
    };
  }
  baud_ = options_.baud > 0 ? options_.baud : baudForModel(options_.model);
}

RplidarDriver::~RplidarDriver() {
  stop();
  port_.close();
}

double RplidarDriver::now() const { return options_.clock(); }

void RplidarDriver::setError(const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  error_ = message;
}

std::string RplidarDriver::lastError() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

RplidarDriver::Counters RplidarDriver::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

RplidarFormat RplidarDriver::format() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return format_;
}

std::vector<RplidarScanModeInfo> RplidarDriver::scanModes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return modes_;
}

LidarHealth RplidarDriver::health() {
  std::lock_guard<std::mutex> lock(mutex_);
  return health_;
}

LidarInfo RplidarDriver::info() {
  std::lock_guard<std::mutex> lock(mutex_);
  return info_;
}

bool RplidarDriver::openPort() {
  if (baud_ <= 0) {
    setError("rplidar " + options_.device + ": unknown model '" + options_.model +
             "' and no baud given");
    return false;
  }
  try {
    port_.open(options_.device, baud_);
  } catch (const std::exception& e) {
    setError(e.what());
    return false;
  }
  stopScan();
  return true;
}

bool RplidarDriver::send(const std::vector<uint8_t>& bytes) {
  if (options_.traffic) options_.traffic(true, bytes.data(), bytes.size(), now());
  return port_.writeAll(bytes.data(), bytes.size());
}

long RplidarDriver::receive(uint8_t* buf, size_t size, double timeout_s) {
  const long n = port_.read(buf, size, timeout_s);
  if (n > 0 && options_.traffic) options_.traffic(false, buf, static_cast<size_t>(n), now());
  return n;
}

bool RplidarDriver::command(const std::vector<uint8_t>& request, uint8_t type,
                            std::vector<uint8_t>& payload) {
  if (!send(request)) {
    setError(port_.lastError());
    return false;
  }
  const double deadline = steadyNow() + options_.command_timeout_s;
  std::vector<uint8_t> in;
  uint8_t buf[512];
  size_t search = 0;
  while (true) {
    // Look for a descriptor of `type`; skip anything else.
    for (; search + RplidarProtocol::kDescriptorSize <= in.size(); ++search) {
      RplidarDescriptor d;
      if (!RplidarProtocol::parseDescriptor(in.data() + search, in.size() - search, d)) continue;
      if (d.data_type != type || d.length > 1024) continue;
      const size_t begin = search + RplidarProtocol::kDescriptorSize;
      if (in.size() - begin >= d.length) {
        payload.assign(in.begin() + static_cast<std::ptrdiff_t>(begin),
                       in.begin() + static_cast<std::ptrdiff_t>(begin + d.length));
        return true;
      }
      break;  // wait for the rest of the payload
    }
    const double left = deadline - steadyNow();
    if (left <= 0.0) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", request.size() > 1 ? request[1] : 0);
      setError("rplidar " + options_.device + ": no answer to command " + hex);
      return false;
    }
    const long n = receive(buf, sizeof buf, std::min(left, 0.05));
    if (n < 0) {
      setError(port_.lastError());
      return false;
    }
    in.insert(in.end(), buf, buf + n);
  }
}

void RplidarDriver::stopScan() {
  const std::vector<uint8_t> req = RplidarProtocol::stop();
  send(req);
  sleepFor(options_.stop_wait_s);
  port_.flushInput();
}

bool RplidarDriver::checkHealth() {
  std::vector<uint8_t> p;
  LidarHealth h;
  if (!command(RplidarProtocol::getHealth(), RplidarProtocol::kAnsDevHealth, p) ||
      !RplidarProtocol::parseHealth(p, h))
    return false;
  if (h.status == LidarHealth::Status::kError) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++counters_.resets;
      health_ = h;
    }
    const std::vector<uint8_t> req = RplidarProtocol::reset();
    send(req);
    sleepFor(options_.reset_wait_s);
    port_.flushInput();
    if (!command(RplidarProtocol::getHealth(), RplidarProtocol::kAnsDevHealth, p) ||
        !RplidarProtocol::parseHealth(p, h))
      return false;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  health_ = h;
  if (h.status == LidarHealth::Status::kError) {
    error_ = "rplidar " + options_.device + ": health error " + std::to_string(h.error_code) +
             " persists after RESET";
    return false;
  }
  return true;
}

bool RplidarDriver::open() {
  stop();
  if (!openPort()) return false;
  std::vector<uint8_t> p;
  LidarInfo info;
  if (!command(RplidarProtocol::getInfo(), RplidarProtocol::kAnsDevInfo, p) ||
      !RplidarProtocol::parseInfo(p, info)) {
    setError("rplidar " + options_.device + ": no device information (GET_INFO): " + lastError());
    port_.close();
    return false;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    info_ = info;
  }
  if (!checkHealth()) {
    port_.close();
    return false;
  }
  return true;
}

bool RplidarDriver::queryModes(int& typical) {
  auto conf = [&](uint32_t type, int mode, std::vector<uint8_t>& value) {
    std::vector<uint8_t> p;
    return command(RplidarProtocol::getLidarConf(type, mode), RplidarProtocol::kAnsLidarConf, p) &&
           RplidarProtocol::parseConf(p, type, value);
  };
  std::vector<uint8_t> v;
  uint32_t count = 0, typ = 0;
  if (!conf(RplidarProtocol::kConfScanModeCount, -1, v) || !RplidarProtocol::confValue(v, 2, count))
    return false;
  if (!conf(RplidarProtocol::kConfTypicalMode, -1, v) || !RplidarProtocol::confValue(v, 2, typ))
    return false;
  std::vector<RplidarScanModeInfo> modes;
  for (uint32_t id = 0; id < std::min<uint32_t>(count, 16); ++id) {
    RplidarScanModeInfo m;
    m.id = static_cast<uint16_t>(id);
    uint32_t x = 0;
    const int mode = static_cast<int>(id);
    if (conf(RplidarProtocol::kConfUsPerSample, mode, v) && RplidarProtocol::confValue(v, 4, x))
      m.us_per_sample = x / 256.0;
    if (conf(RplidarProtocol::kConfMaxDistance, mode, v) && RplidarProtocol::confValue(v, 4, x))
      m.max_distance_m = x / 256.0;
    if (!conf(RplidarProtocol::kConfAnswerType, mode, v) || !RplidarProtocol::confValue(v, 1, x))
      return false;
    m.answer_type = static_cast<uint8_t>(x);
    if (conf(RplidarProtocol::kConfModeName, mode, v))
      m.name.assign(v.begin(), std::find(v.begin(), v.end(), 0));
    modes.push_back(m);
  }
  typical = static_cast<int>(typ);
  std::lock_guard<std::mutex> lock(mutex_);
  modes_ = modes;
  return true;
}

bool RplidarDriver::chooseScanRequest() {
  const std::string& want = options_.scan_mode;
  if (want == "standard") {
    scan_request_ = RplidarProtocol::scan();
    format_ = RplidarFormat::kStandard;
    return true;
  }
  RplidarFormat wanted = RplidarFormat::kStandard;
  if (want == "express") wanted = RplidarFormat::kExpress;
  else if (want == "dense") wanted = RplidarFormat::kDense;
  else if (want == "ultra") wanted = RplidarFormat::kUltra;
  else if (want != "auto") {
    setError("rplidar " + options_.device + ": unknown scan_mode '" + want +
             "' (standard, express, dense, ultra, auto)");
    return false;
  }
  int typical = -1;
  const bool have_modes = queryModes(typical);
  if (!have_modes) {
    port_.flushInput();
    if (want == "auto" || want == "express") {
      // Old firmware without GET_LIDAR_CONF: standard, or legacy express.
      scan_request_ = want == "auto" ? RplidarProtocol::scan() : RplidarProtocol::expressScan(0);
      format_ = want == "auto" ? RplidarFormat::kStandard : RplidarFormat::kExpress;
      return true;
    }
    setError("rplidar " + options_.device + ": scan_mode " + want +
             " needs GET_LIDAR_CONF, which the device did not answer");
    return false;
  }
  const std::vector<RplidarScanModeInfo> modes = scanModes();
  for (const RplidarScanModeInfo& m : modes) {
    RplidarFormat f;
    if (!RplidarProtocol::formatForAnswerType(m.answer_type, f)) continue;
    const bool pick = want == "auto" ? m.id == typical : f == wanted;
    if (!pick) continue;
    format_ = f;
    scan_request_ = f == RplidarFormat::kStandard
                        ? RplidarProtocol::scan()
                        : RplidarProtocol::expressScan(static_cast<uint8_t>(m.id));
    return true;
  }
  if (want == "express") {
    scan_request_ = RplidarProtocol::expressScan(0);
    format_ = RplidarFormat::kExpress;
    return true;
  }
  setError("rplidar " + options_.device + ": the device has no " + want + " scan mode");
  return false;
}

void RplidarDriver::motor(bool on) {
  if (options_.motor == "pwm") {
    const std::vector<uint8_t> req =
        RplidarProtocol::setMotorPwm(static_cast<uint16_t>(on ? options_.motor_pwm : 0));
    send(req);
  } else if (options_.motor == "dtr") {
    port_.setDtr(!on);  // fails harmlessly on a pty
  }
}

bool RplidarDriver::startScan() {
  motor(true);
  sleepFor(options_.motor_spinup_s);
  decoder_.expectDescriptor();
  if (!send(scan_request_)) {
    setError(port_.lastError());
    return false;
  }
  return true;
}

bool RplidarDriver::start() {
  if (running_) return true;
  if (!port_.isOpen() && !open()) return false;
  if (options_.motor != "dtr" && options_.motor != "pwm" && options_.motor != "none") {
    setError("rplidar " + options_.device + ": unknown motor '" + options_.motor +
             "' (dtr, pwm, none)");
    return false;
  }
  if (!chooseScanRequest() || !startScan()) return false;
  quit_ = false;
  running_ = true;
  thread_ = std::thread([this] { run(); });
  return true;
}

void RplidarDriver::stop() {
  if (running_) {
    quit_ = true;
    thread_.join();
    running_ = false;
  }
  if (port_.isOpen()) {
    stopScan();
    motor(false);
  }
}

void RplidarDriver::deliver(std::vector<RplidarRevolution>& revolutions) {
  for (RplidarRevolution& rev : revolutions) {
    Queued q;
    const double dt = rev.stamp - last_stamp_;
    const double period = options_.mount.rate_hz > 0.0 ? 1.0 / options_.mount.rate_hz : 0.1;
    builder_.build(rev, last_stamp_ > 0.0 && dt > 0.0 && dt < 1.0 ? dt : period, q.scan);
    last_stamp_ = rev.stamp;
    q.revolution = std::move(rev);
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.size() >= std::max<size_t>(1, options_.queue_size)) {
      queue_.pop_front();
      ++counters_.queue_overflows;
    }
    queue_.push_back(std::move(q));
    ++counters_.revolutions;
  }
  revolutions.clear();
  ready_.notify_all();
}

void RplidarDriver::run() {
  std::vector<uint8_t> buf(4096);
  std::vector<RplidarRevolution> revs;
  double backoff = options_.reconnect_min_s;
  double next_try = 0.0;
  double last_progress = steadyNow();
  while (!quit_) {
    if (!port_.isOpen()) {
      const double t = steadyNow();
      if (t < next_try) {
        sleepFor(std::min(next_try - t, 0.02));
        continue;
      }
      if (openPort()) {
        checkHealth();  // a device that does not answer still gets the scan command
        if (startScan()) {
          std::lock_guard<std::mutex> lock(mutex_);
          ++counters_.reconnects;
          backoff = options_.reconnect_min_s;
          last_progress = steadyNow();
          continue;
        }
        port_.close();
      }
      next_try = steadyNow() + backoff;
      backoff = std::min(backoff * 2.0, options_.reconnect_max_s);
      continue;
    }
    const long n = receive(buf.data(), buf.size(), 0.05);
    if (n < 0) {
      setError(port_.lastError());
      port_.close();
      std::lock_guard<std::mutex> lock(mutex_);
      ++counters_.disconnects;
      backoff = options_.reconnect_min_s;
      next_try = steadyNow() + backoff;
      continue;
    }
    if (n > 0) {
      decoder_.feed(buf.data(), static_cast<size_t>(n), now(), revs);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        counters_.dropped_packets = decoder_.stats().dropped_packets;
        counters_.dropped_bytes = decoder_.stats().dropped_bytes;
      }
      if (!revs.empty()) {
        last_progress = steadyNow();
        deliver(revs);
      }
    }
    if (steadyNow() - last_progress > options_.stall_timeout_s) {
      // No revolution for too long: stop, check health (RESET on error), rescan.
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counters_.restarts;
      }
      stopScan();
      checkHealth();
      if (!startScan()) port_.close();
      last_progress = steadyNow();
    }
  }
}

bool RplidarDriver::nextRevolution(Scan& scan, double timeout_s) {
  return nextRevolution(scan, timeout_s, nullptr);
}

bool RplidarDriver::nextRevolution(Scan& scan, double timeout_s, RplidarRevolution* raw) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!ready_.wait_for(lock, std::chrono::duration<double>(std::max(0.0, timeout_s)),
                       [this] { return !queue_.empty(); }))
    return false;
  scan = std::move(queue_.front().scan);
  if (raw) *raw = std::move(queue_.front().revolution);
  queue_.pop_front();
  return true;
}

}  // namespace wheelchair_hw
