#include "wheelchair_nav/reachable_area.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

#include "wheelchair_sim/obstacle_grid.h"

namespace wheelchair_nav {

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Point2D;
using wheelchair_hw::Polygon;
using wheelchair_hw::Pose2D;

namespace {
struct Offset {
  int dx, dy;
};

// Cell offsets from base_link's cell that the footprint at `heading` touches.
std::vector<Offset> footprintOffsets(const Polygon& footprint, double heading, double res) {
  std::vector<Point2D> corners;
  const Pose2D at{0.0, 0.0, heading};
  for (const Point2D& v : footprint.vertices()) {
    Point2D w;
    at.transformPoint(v.x, v.y, w.x, w.y);
    corners.push_back(w);
  }
  const Polygon placed(corners);
  const int reach = static_cast<int>(std::ceil(footprint.radiusAbout(0.0, 0.0) / res)) + 1;
  std::vector<Offset> offsets;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const double x = dx * res, y = dy * res;
      if (placed.contains(x, y) || placed.distanceToBoundary(x, y) <= 0.5 * res) offsets.push_back({dx, dy});
    }
  }
  return offsets;
}
}  // namespace

ReachableArea::ReachableArea(Options options) : options_(std::move(options)) {
  if (options_.headings < 1) throw std::invalid_argument("ReachableArea: headings must be >= 1");
}

ReachableArea::Result ReachableArea::compute(const OccupancyGrid& world, const Pose2D& start) const {
  Result r;
  const std::size_t cells = world.cells().size();
  r.area.assign(cells, 0);
  r.positions.assign(cells, 0);
  int sx = 0, sy = 0;
  if (!world.cellOf(start.x, start.y, sx, sy)) return r;

  const wheelchair_sim::ObstacleGrid obstacles(world);  // unknown cells block
  const double res = world.resolution();
  const Polygon& fp = options_.footprint;
  const int k_count = fp.empty() ? 1 : options_.headings;
  std::vector<std::vector<Offset>> offsets(k_count);
  double outer = 0.0, inner = 0.0;  // in cells
  if (!fp.empty()) {
    for (int k = 0; k < k_count; ++k) offsets[k] = footprintOffsets(fp, 2.0 * M_PI * k / k_count, res);
    outer = fp.radiusAbout(0.0, 0.0) / res + 1.0;
    inner = fp.distanceToBoundary(0.0, 0.0) / res;
  }
  auto collides = [&](int cx, int cy, int k) {
    if (obstacles.occupied(cx, cy)) return true;
    if (fp.empty()) return false;
    const float d = obstacles.distance(cx, cy);
    if (d >= outer) return false;
    if (d < inner) return true;
    for (const Offset& o : offsets[k]) {
      const int x = cx + o.dx, y = cy + o.dy;
      if (obstacles.inside(x, y) && obstacles.occupied(x, y)) return true;
    }
    return false;
  };

  // 0 not looked at, 1 free and reached, 2 in collision.
  std::vector<uint8_t> state(cells * static_cast<std::size_t>(k_count), 0);
  auto id = [&](int cx, int cy, int k) { return world.index(cx, cy) * static_cast<std::size_t>(k_count) + k; };
  std::deque<std::size_t> queue;
  auto visit = [&](int cx, int cy, int k) {
    std::size_t i = id(cx, cy, k);
    if (state[i] != 0) return;
    if (collides(cx, cy, k)) {
      state[i] = 2;
      return;
    }
    state[i] = 1;
    queue.push_back(i);
  };
  const double turn = wheelchair_hw::normalizeAngle(start.theta);
  const int k0 = ((static_cast<int>(std::lround(turn / (2.0 * M_PI) * k_count)) % k_count) + k_count) % k_count;
  visit(sx, sy, k0);
  for (int dk = 1; queue.empty() && dk <= k_count / 2; ++dk) {  // the nearest heading that fits
    visit(sx, sy, (k0 + dk) % k_count);
    if (queue.empty()) visit(sx, sy, (k0 - dk + k_count) % k_count);
  }
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    const int k = static_cast<int>(i % k_count);
    const std::size_t cell = i / k_count;
    const int cx = static_cast<int>(cell % world.width()), cy = static_cast<int>(cell / world.width());
    r.positions[cell] = 1;
    if (k_count > 1) {
      visit(cx, cy, (k + 1) % k_count);
      visit(cx, cy, (k + k_count - 1) % k_count);
    }
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx || dy) && world.inside(cx + dx, cy + dy)) visit(cx + dx, cy + dy, k);
      }
    }
  }
  for (uint8_t v : r.positions) r.position_cells += v;

  // The body: free cells within the inscribed radius of a reachable position.
  const wheelchair_sim::ObstacleGrid near_position(world.width(), world.height(), res, world.originX(),
                                                   world.originY(), r.positions);
  for (int y = 0; y < world.height(); ++y) {
    for (int x = 0; x < world.width(); ++x) {
      const int8_t v = world.at(x, y);
      if (v >= 0 && v < 50 && near_position.distance(x, y) <= inner + 1e-9) {
        r.area[world.index(x, y)] = 1;
        ++r.area_cells;
      }
    }
  }
  return r;
}

}  // namespace wheelchair_nav
