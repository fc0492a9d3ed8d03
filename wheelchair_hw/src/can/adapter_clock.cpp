#include "wheelchair_hw/adapter_clock.h"

#include <algorithm>
#include <cmath>

namespace wheelchair_hw {

AdapterClock::AdapterClock() : AdapterClock(Options()) {}

AdapterClock::AdapterClock(Options options) : options_(options) {}

double AdapterClock::toHost(uint32_t count, double host_read_s) {
  const double within = std::fmod(static_cast<double>(count) * options_.tick_s, options_.wrap_s);
  if (!started_) {
    started_ = true;
    offset_ = host_read_s - within;
    last_host_ = host_read_s;
    return host_read_s;
  }
  // The turn of the counter that puts this stamp nearest the expected time.
  const double expected = host_read_s - offset_;
  const double turns = std::round((expected - within) / options_.wrap_s);
  const double adapter_s = within + turns * options_.wrap_s;
  const double elapsed = std::max(0.0, host_read_s - last_host_);
  last_host_ = host_read_s;
  offset_ = std::min(offset_ + options_.drift_rate * elapsed, host_read_s - adapter_s);
  return std::min(adapter_s + offset_, host_read_s);
}

}  // namespace wheelchair_hw
