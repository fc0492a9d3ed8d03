#include "wheelchair_nav/view_gain.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "grid_traversal.h"

namespace wheelchair_nav {

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;

ViewGain::ViewGain(Options options) : options_(std::move(options)) {
  const Options& o = options_;
  auto fail = [](const std::string& what) { throw std::invalid_argument("ViewGain: " + what); };
  if (!(o.max_range_m > 0.0) || !std::isfinite(o.max_range_m)) fail("max_range_m must be finite and > 0");
  if (!(o.beam_step_rad > 0.0) || !(o.beam_step_rad < M_PI)) fail("beam_step_rad must be in (0, pi)");
  if (o.occupied_threshold < 1 || o.occupied_threshold > 100) fail("occupied_threshold must be in 1..100");
  if (options_.sensors.empty()) options_.sensors.push_back(wheelchair_hw::SensorMount());
}

double ViewGain::unknownArea(const OccupancyGrid& map, const Pose2D& pose) const {
  if (map.width() == 0 || map.height() == 0) return 0.0;
  const std::size_t n = static_cast<std::size_t>(map.width()) * static_cast<std::size_t>(map.height());
  if (seen_.size() != n) {
    seen_.assign(n, 0);
    call_ = 0;
  }
  if (++call_ == 0) {  // wrapped round: start the stamps again
    std::fill(seen_.begin(), seen_.end(), 0);
    call_ = 1;
  }
  const double res = map.resolution();
  const std::vector<int8_t>& cells = map.cells();
  const int w = map.width(), h = map.height();
  std::size_t unknown = 0;
  for (const wheelchair_hw::SensorMount& s : options_.sensors) {
    const Pose2D at = pose * s.pose();
    const double range = std::min(options_.max_range_m, s.max_range);
    const int beams = std::max(2, static_cast<int>(std::ceil(s.fov / options_.beam_step_rad)) + 1);
    const double u0 = (at.x - map.originX()) / res, v0 = (at.y - map.originY()) / res;
    if (!(u0 >= 0.0 && v0 >= 0.0 && u0 < w && v0 < h)) continue;
    for (int b = 0; b < beams; ++b) {
      const double a = at.theta - 0.5 * s.fov + s.fov * b / (beams - 1);
      double u1 = u0 + range / res * std::cos(a), v1 = v0 + range / res * std::sin(a);
      double start_u = u0, start_v = v0;  // inside already: only the end is clipped
      if (!detail::clipSegment(start_u, start_v, u1, v1, w - 1e-6, h - 1e-6)) continue;
      detail::traverseSegment(u0, v0, u1, v1, [&](int i, int j) {
        if (i < 0 || j < 0 || i >= w || j >= h) return true;
        const std::size_t c = static_cast<std::size_t>(j) * w + i;
        const int8_t value = cells[c];
        if (value >= options_.occupied_threshold) return true;
        if (value < 0 && seen_[c] != call_) {
          seen_[c] = call_;
          ++unknown;
        }
        return false;
      });
    }
  }
  return static_cast<double>(unknown) * res * res;
}

wheelchair_hw::SensorMount ViewGain::sensorOf(const wheelchair_hw::Scan& scan) {
  wheelchair_hw::SensorMount m = scan.mount;
  if (scan.ranges.empty() || m.fullCircle()) return m;
  const double middle = scan.angle_min + 0.5 * scan.angle_increment * static_cast<double>(scan.ranges.size() - 1);
  m.yaw = wheelchair_hw::normalizeAngle(m.yaw + middle);
  return m;
}

}  // namespace wheelchair_nav
