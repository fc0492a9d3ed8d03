#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "wheelchair_hw/rplidar_protocol.h"
#include "wheelchair_hw/rplidar_revolution.h"

namespace wheelchair_hw {

// Incremental decoder of an RPLidar scan stream: standard 5-byte nodes,
// legacy express capsules, dense capsules and ultra capsules. Bytes go in in
// any chunking; complete revolutions come out. Sync bits, check bits and
// checksums are verified; after garbage it scans for the next valid header.
class RplidarDecoder {
 public:
  struct Options {
    RplidarFormat format = RplidarFormat::kStandard;
    // Skip bytes until a scan response descriptor (A5 5A ..), which then
    // sets the format; what the driver uses after sending a scan command.
    bool expect_descriptor = false;
    // Standard nodes that must check out in a row before resynchronising.
    int resync_nodes = 3;
    // A revolution longer than this is discarded (no boundary seen).
    size_t max_samples = 20000;
  };

  struct Stats {
    uint64_t bytes = 0;            // fed in
    uint64_t packets = 0;          // nodes or capsules accepted
    uint64_t dropped_packets = 0;  // failed checks (each loss of sync counts once)
    uint64_t checksum_errors = 0;  // capsules with a bad checksum
    uint64_t dropped_bytes = 0;    // skipped while resynchronising
    uint64_t skipped_bytes = 0;    // skipped before a descriptor
    uint64_t descriptors = 0;
    uint64_t samples = 0;          // decoded
    uint64_t revolutions = 0;      // delivered
    uint64_t discarded_revolutions = 0;  // too long
  };

  RplidarDecoder() : RplidarDecoder(Options{}) {}
  explicit RplidarDecoder(const Options& options);

  // Forgets all state (not the stats) and decodes `format` from the next byte.
  void reset(RplidarFormat format);
  // Forgets all state and waits for a scan response descriptor.
  void expectDescriptor();
  // Decodes `size` bytes received at `stamp`; appends each revolution
  // completed by them to `out`. Returns how many were appended.
  size_t feed(const uint8_t* data, size_t size, double stamp, std::vector<RplidarRevolution>& out);

  RplidarFormat format() const { return format_; }
  bool waitingForDescriptor() const { return waiting_descriptor_; }
  const Stats& stats() const { return stats_; }

 private:
  void resetState(RplidarFormat format);
  size_t packetSize() const;
  // Each returns the bytes consumed at `p` (0: need more bytes).
  size_t stepDescriptor(const uint8_t* p, size_t n);
  size_t stepStandard(const uint8_t* p, size_t n);
  size_t stepCapsule(const uint8_t* p, size_t n);
  void loseSync(size_t bytes);
  void capsule(const uint8_t* p);
  // Decodes the cached capsule spanning `delta` degrees; `next` is the
  // following capsule (ultra needs its first cabin) or null after a gap.
  void decodeCached(double delta, const uint8_t* next);
  // Appends one sample; `raw_deg` is the uncompensated angle that decides
  // where a revolution ends.
  void sample(double raw_deg, double angle_deg, double distance_mm, uint8_t quality);
  void boundary();
  void clearRevolution();

  Options options_;
  RplidarFormat format_;
  bool waiting_descriptor_ = false;
  bool synced_ = false;
  Stats stats_;
  std::vector<uint8_t> buffer_;
  std::vector<RplidarRevolution>* out_ = nullptr;
  double stamp_ = 0.0;

  RplidarRevolution current_;
  bool started_ = false;  // a boundary has been seen: current_ is a whole turn
  bool have_prev_ = false;
  double prev_raw_ = 0.0;

  // Capsules: the previous one waits for the next start angle.
  std::vector<uint8_t> cached_;
  bool cached_valid_ = false;
  bool gap_ = false;  // packets were lost after the cached capsule
  double cached_start_ = 0.0;
  double last_delta_ = 0.0;
};

}  // namespace wheelchair_hw
