#include "wheelchair_hw/can_base_driver.h"

#include <algorithm>

#include "wheelchair_hw/diff_drive_odometry.h"

namespace wheelchair_hw {

CanBaseDriver::CanBaseDriver(std::unique_ptr<CanTransport> transport, SignalMap map)
    : CanBaseDriver(std::move(transport), std::move(map), Options()) {}

CanBaseDriver::CanBaseDriver(std::unique_ptr<CanTransport> transport, SignalMap map, Options options)
    : transport_(std::move(transport)), map_(std::move(map)), options_(std::move(options)) {}

CanBaseDriver::~CanBaseDriver() { close(); }

double CanBaseDriver::now() const { return options_.clock ? options_.clock() : steadySeconds(); }

bool CanBaseDriver::open() {
  error_.clear();
  left_ = Wheel();
  right_ = Wheel();
  frame_stamp_ = 0.0;
  left_.ticks = map_.find(options_.left_ticks);
  right_.ticks = map_.find(options_.right_ticks);
  left_.velocity = map_.find(options_.left_velocity);
  right_.velocity = map_.find(options_.right_velocity);
  left_command_ = map_.find(options_.left_command);
  right_command_ = map_.find(options_.right_command);
  const bool have_ticks = left_.ticks && right_.ticks;
  const bool have_velocities = left_.velocity && right_.velocity;
  if (!have_ticks && !have_velocities) {
    error_ = "signal map has neither '" + options_.left_ticks + "'/'" + options_.right_ticks + "' nor '" +
             options_.left_velocity + "'/'" + options_.right_velocity + "'";
    return false;
  }
  if (!left_command_ || !right_command_) {
    error_ = "signal map lacks '" + options_.left_command + "' or '" + options_.right_command + "'";
    return false;
  }
  try {
    transport_->open();
  } catch (const std::exception& e) {
    error_ = e.what();
    return false;
  }
  return true;
}

void CanBaseDriver::close() {
  if (transport_) transport_->close();
}

bool CanBaseDriver::take(Wheel& w, const CanFrame& f) {
  bool used = false;
  int64_t raw = 0;
  if (w.ticks && w.ticks->matches(f) && w.ticks->decodeRaw(f, raw)) {
    // Counts may carry a sign (scale -1 for a mirrored motor) or an offset.
    const bool unit_scale = w.ticks->scale == 1.0 || w.ticks->scale == -1.0;
    int64_t counts = raw;
    if (w.ticks->scale != 1.0 || w.ticks->offset != 0.0) {
      counts = static_cast<int64_t>(static_cast<double>(raw) * w.ticks->scale + w.ticks->offset);
    }
    if (w.seen) {
      w.ticks_total += DiffDriveOdometry::wrapDelta(counts, w.last_raw, unit_scale ? w.ticks->bits : 64);
    } else {
      w.ticks_total = counts;
      w.seen = true;
    }
    w.last_raw = counts;
    w.fresh = true;
    used = true;
  }
  double v = 0.0;
  if (w.velocity && w.velocity->matches(f) && w.velocity->decode(f, v)) {
    w.velocity_value = v;
    w.fresh_velocity = true;
    if (!w.ticks) w.fresh = true;
    used = true;
  }
  return used;
}

bool CanBaseDriver::handle(const CanFrame& f) {
  const bool l = take(left_, f);
  const bool r = take(right_, f);
  if (!l && !r) ++ignored_;
  if ((l || r) && f.stamp > 0) frame_stamp_ = std::max(frame_stamp_, f.stamp);
  return left_.fresh && right_.fresh;
}

bool CanBaseDriver::read(WheelState& state, double timeout_s) {
  if (!transport_->isOpen()) return false;
  const double deadline = steadySeconds() + std::max(0.0, timeout_s);
  bool complete = left_.fresh && right_.fresh;
  while (!complete) {
    const double left = deadline - steadySeconds();
    CanFrame f;
    if (left <= 0 || !transport_->receive(f, left)) break;
    complete = handle(f);
  }
  if (!left_.fresh && !right_.fresh) return false;
  state = WheelState();
  // The arrival of the newest frame in it; the read time when unstamped.
  state.stamp = frame_stamp_ > 0 ? frame_stamp_ : now();
  frame_stamp_ = 0.0;
  state.has_ticks = left_.ticks && right_.ticks && left_.seen && right_.seen;
  state.left_ticks = left_.ticks_total;
  state.right_ticks = right_.ticks_total;
  state.has_velocities = left_.velocity && right_.velocity;
  state.left_velocity = left_.velocity_value;
  state.right_velocity = right_.velocity_value;
  left_.fresh = right_.fresh = false;
  left_.fresh_velocity = right_.fresh_velocity = false;
  return state.has_ticks || state.has_velocities;
}

bool CanBaseDriver::write(const WheelCommand& command) {
  if (!transport_->isOpen() || !left_command_ || !right_command_) return false;
  std::map<std::string, double> values{{left_command_->name, command.left_velocity},
                                       {right_command_->name, command.right_velocity}};
  bool ok = true;
  for (const CanFrame& f : map_.encode(values)) ok = transport_->send(f) && ok;
  return ok;
}

}  // namespace wheelchair_hw
