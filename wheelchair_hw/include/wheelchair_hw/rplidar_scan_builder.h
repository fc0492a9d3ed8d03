#pragma once

#include "wheelchair_hw/rplidar_revolution.h"
#include "wheelchair_hw/scan.h"

namespace wheelchair_hw {

// Turns a revolution of device samples (clockwise degrees, mm) into a Scan:
// counter-clockwise radians (REP-103) on a fixed grid over the mount's FOV,
// metres, +inf where no sample returned (REP-117).
class RplidarScanBuilder {
 public:
  struct Options {
    SensorMount mount;
    // Beams of the grid; 0: the mount's beams; -1: one per sample of each
    // revolution (the grid then changes with the motor speed).
    int beams = 0;
    // Added to every angle (rad, CCW): the device's 0° in the sensor frame.
    double angle_offset = 0.0;
  };

  RplidarScanBuilder() = default;
  explicit RplidarScanBuilder(const Options& options) : options_(options) {}

  // `scan_time` is the duration of the revolution (s). Several samples in one
  // beam: the nearest wins.
  Scan build(const RplidarRevolution& revolution, double scan_time) const;
  void build(const RplidarRevolution& revolution, double scan_time, Scan& scan) const;

  // A clockwise device angle (deg) as a counter-clockwise angle (rad) in (-pi, pi].
  static double rosAngle(double cw_deg, double offset_rad = 0.0);

  const Options& options() const { return options_; }

 private:
  Options options_;
};

}  // namespace wheelchair_hw
