#include "wheelchair_hw/lcm_can_transport.h"

namespace wheelchair_hw {

LcmCanTransport::LcmCanTransport(std::unique_ptr<CanTransport> inner, LcmTraffic& traffic, std::string bus,
                                 CanClock clock)
    : inner_(std::move(inner)), traffic_(traffic), bus_(std::move(bus)), clock_(std::move(clock)) {}

bool LcmCanTransport::send(const CanFrame& frame) {
  const bool ok = inner_->send(frame);
  if (ok) traffic_.publishCan(bus_, now(), LcmDirection::kTx, frame);
  return ok;
}

bool LcmCanTransport::receive(CanFrame& frame, double timeout_s) {
  if (!inner_->receive(frame, timeout_s)) return false;
  // Recorded at its arrival stamp, so that a replay gives the same stamps.
  traffic_.publishCan(bus_, frame.stamp > 0 ? frame.stamp : now(), LcmDirection::kRx, frame);
  return true;
}

}  // namespace wheelchair_hw
