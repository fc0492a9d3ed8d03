#include "wheelchair_nav/map_padding.h"

#include <algorithm>
#include <cmath>

namespace wheelchair_nav {

using wheelchair_hw::OccupancyGrid;

bool holdsWithMargin(const OccupancyGrid& map, double x, double y, double margin) {
  const double res = map.resolution();
  return x - margin >= map.originX() && y - margin >= map.originY() && x + margin <= map.originX() + map.width() * res &&
         y + margin <= map.originY() + map.height() * res;
}

OccupancyGrid padToInclude(const OccupancyGrid& map, double x, double y, double margin) {
  const double res = map.resolution();
  const double x0 = std::min(map.originX(), x - margin), y0 = std::min(map.originY(), y - margin);
  const double x1 = std::max(map.originX() + map.width() * res, x + margin);
  const double y1 = std::max(map.originY() + map.height() * res, y + margin);
  const int dx = static_cast<int>(std::ceil((map.originX() - x0) / res - 1e-9));
  const int dy = static_cast<int>(std::ceil((map.originY() - y0) / res - 1e-9));
  if (dx == 0 && dy == 0 && x1 <= map.originX() + map.width() * res && y1 <= map.originY() + map.height() * res) {
    return map;
  }
  const int w = dx + static_cast<int>(std::ceil((x1 - map.originX()) / res - 1e-9));
  const int h = dy + static_cast<int>(std::ceil((y1 - map.originY()) / res - 1e-9));
  OccupancyGrid out(w, h, res, map.originX() - dx * res, map.originY() - dy * res);
  for (int cy = 0; cy < map.height(); ++cy) {
    for (int cx = 0; cx < map.width(); ++cx) out.set(cx + dx, cy + dy, map.at(cx, cy));
  }
  return out;
}

bool clearUnknownUnderFootprint(OccupancyGrid& map, const wheelchair_hw::Polygon& footprint,
                                const wheelchair_hw::Pose2D& pose) {
  const double res = map.resolution();
  const double reach = footprint.radiusAbout(0.0, 0.0);
  const int cx0 = std::max(0, static_cast<int>(std::floor((pose.x - reach - map.originX()) / res)));
  const int cy0 = std::max(0, static_cast<int>(std::floor((pose.y - reach - map.originY()) / res)));
  const int cx1 = std::min(map.width() - 1, static_cast<int>(std::floor((pose.x + reach - map.originX()) / res)));
  const int cy1 = std::min(map.height() - 1, static_cast<int>(std::floor((pose.y + reach - map.originY()) / res)));
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  bool changed = false;
  for (int cy = cy0; cy <= cy1; ++cy) {
    for (int cx = cx0; cx <= cx1; ++cx) {
      if (map.at(cx, cy) != OccupancyGrid::kUnknown) continue;
      // The cell's centre in base_link.
      const double dx = map.originX() + (cx + 0.5) * res - pose.x, dy = map.originY() + (cy + 0.5) * res - pose.y;
      if (!footprint.contains(c * dx + s * dy, -s * dx + c * dy)) continue;
      map.set(cx, cy, OccupancyGrid::kFree);
      changed = true;
    }
  }
  return changed;
}

}  // namespace wheelchair_nav
