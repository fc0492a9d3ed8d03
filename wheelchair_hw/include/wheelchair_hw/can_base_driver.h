#pragma once

#include <memory>
#include <string>

#include "wheelchair_hw/base_driver.h"
#include "wheelchair_hw/can_clock.h"
#include "wheelchair_hw/can_signal.h"
#include "wheelchair_hw/can_transport.h"
#include "wheelchair_hw/signal_map.h"

namespace wheelchair_hw {

// The drive base on a CAN bus: encoder frames in, wheel velocity command
// frame(s) out, the frame layout from a SignalMap. Encoder counters are
// unwrapped at their signal's width, so left_ticks/right_ticks run on as
// 64-bit counts. A state is stamped with the arrival of its newest frame, so
// a burst of frames that queued up still gives the right wheel speeds.
class CanBaseDriver : public BaseDriver {
 public:
  struct Options {
    std::string left_ticks = "left_encoder_ticks";
    std::string right_ticks = "right_encoder_ticks";
    std::string left_velocity = "left_wheel_velocity";    // optional
    std::string right_velocity = "right_wheel_velocity";  // optional
    std::string left_command = "left_wheel_velocity_command";
    std::string right_command = "right_wheel_velocity_command";
    // Stamps of frames the transport left unstamped; give the transport the
    // same clock. Default steady clock.
    CanClock clock;
  };

  CanBaseDriver(std::unique_ptr<CanTransport> transport, SignalMap map);
  CanBaseDriver(std::unique_ptr<CanTransport> transport, SignalMap map, Options options);
  ~CanBaseDriver() override;

  // False (and lastError() says why) when the transport cannot be opened or a
  // required signal is missing from the map.
  bool open() override;
  void close() override;
  // True once both wheels have reported since the last call, or at the
  // timeout when at least one has.
  bool read(WheelState& state, double timeout_s) override;
  bool write(const WheelCommand& command) override;

  const std::string& lastError() const { return error_; }
  CanTransport& transport() { return *transport_; }
  uint64_t framesIgnored() const { return ignored_; }

 private:
  struct Wheel {
    const CanSignal* ticks = nullptr;
    const CanSignal* velocity = nullptr;
    bool seen = false;       // a first count arrived
    bool fresh = false;      // new since the last read()
    bool fresh_velocity = false;
    int64_t last_raw = 0;
    int64_t ticks_total = 0;
    double velocity_value = 0.0;
  };
  bool handle(const CanFrame& frame);
  bool take(Wheel& w, const CanFrame& frame);
  double now() const;

  std::unique_ptr<CanTransport> transport_;
  SignalMap map_;
  Options options_;
  Wheel left_, right_;
  const CanSignal* left_command_ = nullptr;
  const CanSignal* right_command_ = nullptr;
  std::string error_;
  uint64_t ignored_ = 0;
  double frame_stamp_ = 0.0;  // newest arrival stamp taken since the last read()
};

}  // namespace wheelchair_hw
