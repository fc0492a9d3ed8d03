#pragma once

#include <string>

#include "wheelchair_hw/scan.h"

namespace wheelchair_hw {

struct LidarHealth {
  enum class Status { kGood, kWarning, kError };
  Status status = Status::kGood;
  int error_code = 0;
};

struct LidarInfo {
  std::string model;
  std::string firmware;
  std::string hardware;
  std::string serial_number;
};

// A 2D LiDAR behind one interface: real device, simulator or replay.
class LidarDriver {
 public:
  virtual ~LidarDriver() = default;
  virtual bool open() = 0;
  virtual bool start() = 0;
  virtual void stop() = 0;
  // Blocks for at most timeout_s; false when no revolution completed.
  virtual bool nextRevolution(Scan& scan, double timeout_s) = 0;
  virtual LidarHealth health() = 0;
  virtual LidarInfo info() = 0;
};

}  // namespace wheelchair_hw
