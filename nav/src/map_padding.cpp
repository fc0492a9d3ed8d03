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

}  // namespace wheelchair_nav
