#include "placement_opt/placement_state.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

namespace placement_opt {

namespace {
// Values on the optimiser's grids compare exactly after rounding to 1e-6.
long long quantum(double v) { return std::llround(v * 1e6); }

auto tie(const SensorGene& g) {
  return std::make_tuple(quantum(g.s), quantum(g.yaw_deg), quantum(g.fov_deg), quantum(g.range_m), quantum(g.z_m),
                         quantum(g.beams_per_deg));
}
}  // namespace

bool SensorGene::operator<(const SensorGene& o) const { return tie(*this) < tie(o); }
bool SensorGene::operator==(const SensorGene& o) const { return tie(*this) == tie(o); }

void PlacementState::canonicalize() { std::sort(sensors.begin(), sensors.end()); }

std::string PlacementState::key() const {
  PlacementState c = *this;
  c.canonicalize();
  std::string out;
  char buf[160];
  // -0.0 (what rounding a small negative gives) and 0.0 are one value: one key.
  auto clean = [](double v) { return std::fabs(v) < 5e-7 ? 0.0 : v; };
  for (const SensorGene& g : c.sensors) {
    std::snprintf(buf, sizeof(buf), "%s%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", out.empty() ? "" : ";", clean(g.s),
                  clean(g.yaw_deg), clean(g.fov_deg), clean(g.range_m), clean(g.z_m), clean(g.beams_per_deg));
    out += buf;
  }
  return out;
}

std::string PlacementState::describe() const {
  std::string out;
  char buf[160];
  for (const SensorGene& g : sensors) {
    std::snprintf(buf, sizeof(buf), "%s(%.2f, %.0f, %.0f, %.0f, z %.2f, %.1f/deg)", out.empty() ? "" : " ", g.s,
                  g.yaw_deg, g.fov_deg, g.range_m, g.z_m, g.beams_per_deg);
    out += buf;
  }
  return out;
}

}  // namespace placement_opt
