#pragma once

#include <cstdint>
#include <vector>

#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/scan.h"
#include "wheelchair_hw/sensor_mount.h"

namespace wheelchair_nav {

// What a pose would show the chair's LiDARs of the map's unknown space: the
// unknown cells their beams reach from there, each beam stopping at an
// occupied cell or at a range limit (through unknown cells, optimistically).
// The gain of a next-best-view explorer. Keeps scratch space: one caller at a time.
class ViewGain {
 public:
  struct Options {
    std::vector<wheelchair_hw::SensorMount> sensors;  // base_link frame; empty: one 180 degree front LiDAR
    double max_range_m = 6.0;    // counts no further than this (and a sensor's own max_range)
    double beam_step_rad = 0.0175;  // one beam per degree
    int occupied_threshold = 65;  // map values >= this stop a beam
  };

  // Throws std::invalid_argument naming a bad option.
  ViewGain() : ViewGain(Options()) {}
  explicit ViewGain(Options options);

  // Unknown area (m2) the sensors would see from `pose` (map frame). Each cell counts once.
  double unknownArea(const wheelchair_hw::OccupancyGrid& map, const wheelchair_hw::Pose2D& pose) const;

  const Options& options() const { return options_; }

  // The sensor of a scan as this counts it: the scan's mount turned so that
  // its field of view is centred on the scan's middle beam (a LaserScan's
  // angles need not be symmetric, nor counter-clockwise).
  static wheelchair_hw::SensorMount sensorOf(const wheelchair_hw::Scan& scan);

 private:
  Options options_;
  mutable std::vector<uint32_t> seen_;  // per cell: the call that last counted it
  mutable uint32_t call_ = 0;
};

}  // namespace wheelchair_nav
