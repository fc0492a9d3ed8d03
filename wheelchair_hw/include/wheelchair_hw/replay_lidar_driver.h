#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "wheelchair_hw/lidar_driver.h"
#include "wheelchair_hw/replay_log_cursor.h"
#include "wheelchair_hw/rplidar_decoder.h"
#include "wheelchair_hw/rplidar_scan_builder.h"

namespace wheelchair_hw {

// The `replay` LiDAR backend: the serial chunks of one RPLidar recorded in an
// LCM log (LcmTraffic's HW_SERIAL_<name>) go through the same RplidarDecoder
// and RplidarScanBuilder as on the live driver, with the recorded stamps, so
// a real drive re-runs offline bit for bit. Recorded tx chunks that start a
// scan make the decoder wait for the next response descriptor, as
// RplidarDriver does when it sends them. Single-threaded: the revolutions are
// decoded in nextRevolution().
class ReplayLidarDriver : public LidarDriver {
 public:
  struct Options {
    std::string log_path;
    std::string channel = "HW_SERIAL_laser";
    bool realtime = false;  // false: as fast as possible
    double speed = 1.0;     // with realtime
    // As the live driver: skip to the scan response descriptor first.
    RplidarDecoder::Options decoder = [] {
      RplidarDecoder::Options o;
      o.expect_descriptor = true;
      return o;
    }();
    bool follow_commands = true;  // tx scan requests reset the decoder
    SensorMount mount;            // stamped into every scan
    int beams = 0;                // 0: mount.beams; -1: one per sample
    double angle_offset = 0.0;    // rad, CCW
  };

  struct Counters {
    uint64_t chunks = 0;       // rx chunks decoded
    uint64_t commands = 0;     // tx chunks seen
    uint64_t revolutions = 0;  // handed out
  };

  explicit ReplayLidarDriver(Options options);

  // Opens the log; false with lastError() (naming the file) on failure.
  bool open() override;
  bool start() override;
  void stop() override;
  // The next recorded revolution; false at the end of the log, on a bad log
  // (lastError() names the file and the byte offset) or, with realtime, when
  // none falls due within timeout_s.
  bool nextRevolution(Scan& scan, double timeout_s) override;
  bool nextRevolution(Scan& scan, double timeout_s, RplidarRevolution* raw);
  LidarHealth health() override;
  LidarInfo info() override;

  // The whole log was replayed (or it ended on an error).
  bool finished() const { return cursor_.finished() && queue_.empty(); }
  const std::string& lastError() const { return error_; }
  const RplidarDecoder::Stats& decoderStats() const { return decoder_.stats(); }
  const Counters& counters() const { return counters_; }

 private:
  // Reads one event; false when none is available now.
  bool step(double timeout_s);

  Options options_;
  ReplayLogCursor cursor_;
  RplidarDecoder decoder_;
  RplidarScanBuilder builder_;
  std::deque<RplidarRevolution> queue_;
  std::vector<RplidarRevolution> decoded_;
  double last_stamp_ = 0.0;
  bool open_ = false;
  bool running_ = false;
  std::string error_;
  Counters counters_;
};

}  // namespace wheelchair_hw
