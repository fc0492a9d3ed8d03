#include "wheelchair_hw/replay_base_driver.h"

namespace wheelchair_hw {

ReplayBaseDriver::ReplayBaseDriver(SignalMap map, Options options) {
  ReplayLogCursor::Options c;
  c.log_path = options.log_path;
  c.channel = options.channel;
  c.realtime = options.realtime;
  c.speed = options.speed;
  auto transport = std::make_unique<ReplayCanTransport>(c);
  transport_ = transport.get();
  CanBaseDriver::Options d = options.driver;
  // The state is stamped with the recorded time of the frame that completed it.
  const ReplayCanTransport* t = transport_;
  d.clock = [t] { return t->lastStamp(); };
  driver_ = std::make_unique<CanBaseDriver>(std::move(transport), std::move(map), std::move(d));
}

bool ReplayBaseDriver::open() { return driver_->open(); }

void ReplayBaseDriver::close() { driver_->close(); }

bool ReplayBaseDriver::read(WheelState& state, double timeout_s) { return driver_->read(state, timeout_s); }

bool ReplayBaseDriver::write(const WheelCommand& command) { return driver_->write(command); }

std::string ReplayBaseDriver::lastError() const {
  if (!transport_->error().empty()) return transport_->error();
  return driver_->lastError();
}

}  // namespace wheelchair_hw
