#include "wheelchair_hw/rplidar_scan_builder.h"

#include <cmath>
#include <limits>

namespace wheelchair_hw {

double RplidarScanBuilder::rosAngle(double cw_deg, double offset_rad) {
  return normalizeAngle(-cw_deg * M_PI / 180.0 + offset_rad);
}

Scan RplidarScanBuilder::build(const RplidarRevolution& revolution, double scan_time) const {
  Scan scan;
  build(revolution, scan_time, scan);
  return scan;
}

void RplidarScanBuilder::build(const RplidarRevolution& revolution, double scan_time,
                               Scan& scan) const {
  scan.mount = options_.mount;
  int beams = options_.beams == 0 ? options_.mount.beams : options_.beams;
  if (beams < 0) beams = static_cast<int>(revolution.samples.size());
  if (beams < 1) beams = 1;
  scan.mount.beams = beams;
  scan.stamp = revolution.stamp;
  scan.scan_time = scan_time;
  scan.angle_min = scan.mount.angleMin();
  scan.angle_increment = scan.mount.angleIncrement();
  scan.ranges.assign(static_cast<size_t>(beams), std::numeric_limits<float>::infinity());
  const bool full = scan.mount.fullCircle();
  const double inc = scan.angle_increment;
  if (inc <= 0.0) return;
  const double inv = 1.0 / inc;
  const double two_pi = 2.0 * M_PI;
  for (const RplidarSample& s : revolution.samples) {
    if (!(s.distance_mm > 0.0f)) continue;
    double a = -static_cast<double>(s.angle_deg) * (M_PI / 180.0) + options_.angle_offset;
    // Beam index relative to angle_min, with the angle wrapped into one turn.
    double rel = a - scan.angle_min;
    rel -= two_pi * std::floor(rel / two_pi);
    long i = std::lround(rel * inv);
    if (full) {
      if (i >= beams) i -= beams;
    } else if (i >= beams) {
      // Past the FOV's far end: maybe just before angle_min (rel near 2 pi).
      const long back = std::lround((rel - two_pi) * inv);
      if (back != 0) continue;
      i = 0;
    }
    const float r = s.distance_mm * 0.001f;
    float& slot = scan.ranges[static_cast<size_t>(i)];
    if (r < slot) slot = r;
  }
}

}  // namespace wheelchair_hw
