#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>

#include "wheelchair_hw/can_frame.h"
#include "wheelchair_hw/lcm_messages.h"
#include "wheelchair_hw/wheel_state.h"

struct _lcm_t;

namespace wheelchair_hw {

// Publishes the HAL's raw traffic on LCM (messages: lcm_messages.h), so that
// lcm-logger records a real drive and the replay backends re-run it:
//
//   <serial_prefix><name>  serial byte chunks of one LiDAR (rx and tx)
//   <can_prefix><bus>      CAN frames of one bus (rx and tx)
//   <motor_channel>        wheel velocity commands
//
// When LCM cannot be created (no multicast route, a bad URL) the constructor
// does not throw: error() says why and every publish is a counted no-op.
// Thread-safe: drivers on several threads may share one instance.
class LcmTraffic {
 public:
  struct Options {
    // TTL 0: the traffic stays on this machine. "file:///path?mode=w"
    // writes a log directly; "" is the no-op publisher.
    std::string provider_url = "udpm://239.255.76.67:7667?ttl=0";
    std::string serial_prefix = "HW_SERIAL_";
    std::string can_prefix = "HW_CAN_";
    std::string motor_channel = "HW_MOTOR_CMD";
  };

  struct Counters {
    uint64_t published = 0;
    uint64_t bytes = 0;         // message bytes published
    uint64_t not_published = 0;  // no LCM: dropped without trying
    uint64_t failed = 0;        // lcm_publish reported an error
  };

  LcmTraffic() : LcmTraffic(Options{}) {}
  explicit LcmTraffic(const Options& options);
  ~LcmTraffic();
  LcmTraffic(const LcmTraffic&) = delete;
  LcmTraffic& operator=(const LcmTraffic&) = delete;

  // True when LCM is up; otherwise error() says why.
  bool ok() const { return lcm_ != nullptr; }
  const std::string& error() const { return error_; }

  // Each returns true when the message went out.
  bool publishSerial(const std::string& name, double stamp, LcmDirection direction, const uint8_t* data,
                     size_t size);
  bool publishCan(const std::string& bus, double stamp, LcmDirection direction, const CanFrame& frame);
  bool publishMotorCommand(double stamp, const WheelCommand& command);
  // Any message on any channel (already encoded).
  bool publish(const std::string& channel, const uint8_t* data, size_t size);

  std::string serialChannel(const std::string& name) const { return options_.serial_prefix + name; }
  std::string canChannel(const std::string& bus) const { return options_.can_prefix + bus; }
  const Options& options() const { return options_; }
  Counters counters() const;

 private:
  Options options_;
  _lcm_t* lcm_ = nullptr;
  std::string error_;
  mutable std::mutex mutex_;
  Counters counters_;
};

}  // namespace wheelchair_hw
