#include "wheelchair_sim/footprint_checker.h"

#include <algorithm>
#include <cmath>

namespace wheelchair_sim {

using wheelchair_hw::Point2D;
using wheelchair_hw::Polygon;
using wheelchair_hw::Pose2D;

FootprintChecker::FootprintChecker(const ObstacleGrid& grid, const Polygon& footprint)
    : grid_(&grid), footprint_(footprint), radius_(footprint.radiusAbout(0.0, 0.0)) {}

bool FootprintChecker::collides(const Pose2D& pose) const {
  const ObstacleGrid& g = *grid_;
  const double res = g.resolution();
  // Far from everything: the circle round the footprint is clear.
  if (g.clearance(pose.x, pose.y) > radius_ + 2.0 * res) return false;

  std::vector<Point2D> corners;
  corners.reserve(footprint_.vertices().size());
  double min_x = 1e18, max_x = -1e18, min_y = 1e18, max_y = -1e18;
  for (const Point2D& v : footprint_.vertices()) {
    Point2D w;
    pose.transformPoint(v.x, v.y, w.x, w.y);
    corners.push_back(w);
    min_x = std::min(min_x, w.x);
    max_x = std::max(max_x, w.x);
    min_y = std::min(min_y, w.y);
    max_y = std::max(max_y, w.y);
  }
  const Polygon placed(corners);
  const double half = 0.5 * res;
  const int x0 = static_cast<int>(std::floor((min_x - half - g.originX()) / res));
  const int x1 = static_cast<int>(std::floor((max_x + half - g.originX()) / res));
  const int y0 = static_cast<int>(std::floor((min_y - half - g.originY()) / res));
  const int y1 = static_cast<int>(std::floor((max_y + half - g.originY()) / res));
  for (int cy = std::max(0, y0); cy <= std::min(g.height() - 1, y1); ++cy) {
    for (int cx = std::max(0, x0); cx <= std::min(g.width() - 1, x1); ++cx) {
      if (!g.occupied(cx, cy)) continue;
      const double x = g.originX() + (cx + 0.5) * res, y = g.originY() + (cy + 0.5) * res;
      if (placed.contains(x, y) || placed.distanceToBoundary(x, y) <= half) return true;
    }
  }
  return false;
}

}  // namespace wheelchair_sim
