#include "wheelchair_hw/lcm_traffic.h"

#include <lcm/lcm.h>

#include <vector>

namespace wheelchair_hw {

LcmTraffic::LcmTraffic(const Options& options) : options_(options) {
  if (options_.provider_url.empty()) {
    error_ = "LCM traffic publishing disabled (empty provider URL)";
    return;
  }
  lcm_ = lcm_create(options_.provider_url.c_str());
  if (!lcm_) {
    error_ = "LCM: cannot create a publisher on '" + options_.provider_url +
             "' (for udpm: no multicast route? try `ip route add 239.0.0.0/8 dev lo`); "
             "raw traffic is not published";
  }
}

LcmTraffic::~LcmTraffic() {
  if (lcm_) lcm_destroy(lcm_);
}

LcmTraffic::Counters LcmTraffic::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

bool LcmTraffic::publish(const std::string& channel, const uint8_t* data, size_t size) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!lcm_) {
    ++counters_.not_published;
    return false;
  }
  if (size > 0x7FFFFFFFu || lcm_publish(lcm_, channel.c_str(), data, static_cast<unsigned int>(size)) != 0) {
    ++counters_.failed;
    return false;
  }
  ++counters_.published;
  counters_.bytes += size;
  return true;
}

bool LcmTraffic::publishSerial(const std::string& name, double stamp, LcmDirection direction,
                               const uint8_t* data, size_t size) {
  if (!ok()) return publish(std::string(), nullptr, 0);  // counts the no-op
  LcmSerialChunk m;
  m.stamp_ns = lcmStampNs(stamp);
  m.direction = direction;
  if (size > 0) m.bytes.assign(data, data + size);
  const std::vector<uint8_t> msg = encodeLcmMessage(m);
  return publish(serialChannel(name), msg.data(), msg.size());
}

bool LcmTraffic::publishCan(const std::string& bus, double stamp, LcmDirection direction,
                            const CanFrame& frame) {
  if (!ok()) return publish(std::string(), nullptr, 0);
  LcmCanFrame m;
  m.stamp_ns = lcmStampNs(stamp);
  m.direction = direction;
  m.frame = frame;
  if (m.frame.dlc > 8) m.frame.dlc = 8;
  const std::vector<uint8_t> msg = encodeLcmMessage(m);
  return publish(canChannel(bus), msg.data(), msg.size());
}

bool LcmTraffic::publishMotorCommand(double stamp, const WheelCommand& command) {
  if (!ok()) return publish(std::string(), nullptr, 0);
  LcmMotorCommand m;
  m.stamp_ns = lcmStampNs(stamp);
  m.left = command.left_velocity;
  m.right = command.right_velocity;
  const std::vector<uint8_t> msg = encodeLcmMessage(m);
  return publish(options_.motor_channel, msg.data(), msg.size());
}

}  // namespace wheelchair_hw
