#pragma once

namespace placement_opt {

// One LiDAR's placement and configuration as the optimiser sees it: where on
// the perimeter, which way (degrees in base_link, within its side's limits,
// Table 4.1), how wide, how far, how high, how many beams per degree.
struct SensorGene {
  double s = 0.36;        // perimeter coordinate (m)
  double yaw_deg = 0.0;   // in base_link, counter-clockwise
  double fov_deg = 180.0;
  double range_m = 20.0;  // max range
  double z_m = 0.24;      // height above the floor
  double beams_per_deg = 2.0;

  bool operator<(const SensorGene& o) const;
  bool operator==(const SensorGene& o) const;
};

}  // namespace placement_opt
