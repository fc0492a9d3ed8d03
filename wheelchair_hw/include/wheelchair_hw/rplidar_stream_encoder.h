#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "wheelchair_hw/rplidar_protocol.h"

namespace wheelchair_hw {

// The device side of the scan streams: builds nodes and capsules from
// samples, for tests, benchmarks, fuzz seeds and emulators.
class RplidarStreamEncoder {
 public:
  // A standard 5-byte node (angle clockwise, degrees; distance mm).
  static void node(std::vector<uint8_t>& out, double angle_deg, double distance_mm,
                   uint8_t quality, bool start);
  // A legacy express capsule: 32 distances (mm, < 16384) and their angle
  // compensations dθ (degrees, q3, in [-4, 3.875]).
  static void expressCapsule(std::vector<uint8_t>& out, double start_deg, bool start_flag,
                             const uint16_t distance_mm[32], const double dtheta_deg[32]);
  // A dense capsule: 40 distances (mm).
  static void denseCapsule(std::vector<uint8_t>& out, double start_deg, bool start_flag,
                           const uint16_t distance_mm[40]);
  // An ultra capsule: 96 distances (mm); the last cabin predicts from the
  // first distance of the next capsule.
  static void ultraCapsule(std::vector<uint8_t>& out, double start_deg, bool start_flag,
                           const int distance_mm[96], int next_first_distance_mm);
  // Variable-scale 12-bit code of a distance (mm) and its scale level.
  static int ultraMajor(int distance_mm, int& level);

  // Samples per packet of a format (1 for standard nodes).
  static int samplesPerPacket(RplidarFormat format);

  // A stream of `revolutions` whole turns of `samples_per_revolution` samples
  // (preceded by a short lead-in and followed by what closes the last turn),
  // optionally behind a scan response descriptor. `distance_mm(angle_deg)`
  // gives the range at each clockwise angle (default: a 2-4 m room).
  static std::vector<uint8_t> synthetic(RplidarFormat format, int revolutions,
                                        int samples_per_revolution, bool with_descriptor,
                                        const std::function<double(double)>& distance_mm = {});
};

}  // namespace wheelchair_hw
