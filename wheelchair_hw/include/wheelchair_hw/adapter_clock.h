#pragma once

#include <cstdint>

namespace wheelchair_hw {

// Maps an adapter's wrapping millisecond counter (SLCAN's Z1 stamps run
// 0..59999) onto the host clock. Each stamp is unwrapped to the turn nearest
// the host's reading, and the offset is the smallest (host read time -
// adapter time) seen: the reading with the least transfer delay. The offset
// may rise by drift_rate per second so that a slower adapter crystal, or a
// first reading that came late, is followed.
class AdapterClock {
 public:
  struct Options {
    double wrap_s = 60.0;       // the counter's period
    double tick_s = 0.001;      // one count
    double drift_rate = 2e-4;   // s per s the offset may rise
  };

  AdapterClock();
  explicit AdapterClock(Options options);

  // The host time at which the adapter stamped `count`, read by the host at
  // host_read_s (seconds, any monotonic clock). Never after host_read_s.
  double toHost(uint32_t count, double host_read_s);
  void reset() { started_ = false; }
  // Current estimate of host time minus unwrapped adapter time.
  double offset() const { return offset_; }

 private:
  Options options_;
  bool started_ = false;
  double offset_ = 0.0;
  double last_host_ = 0.0;
};

}  // namespace wheelchair_hw
