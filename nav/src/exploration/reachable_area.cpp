#include "wheelchair_nav/reachable_area.h"

#include <algorithm>
#include <cmath>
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
  // Cells where the footprint fits at every heading ("open": the chair turns
  // freely there, so all headings are one state) or at none; the rest are
  // checked per heading.
  enum : uint8_t { kMixed = 0, kOpen = 1, kBlocked = 2 };
  auto classOf = [&](int cx, int cy) -> uint8_t {
    if (obstacles.occupied(cx, cy)) return kBlocked;
    if (fp.empty()) return kOpen;
    const float d = obstacles.distance(cx, cy);
    if (d >= outer) return kOpen;
    if (d < inner) return kBlocked;
    return kMixed;
  };
  // The footprint's cells per heading as row runs (the offsets come row by row).
  struct Run {
    int dy, dx0, dx1;
  };
  std::vector<std::vector<Run>> runs(k_count);
  for (int k = 0; k < k_count; ++k) {
    for (const Offset& o : offsets[k]) {
      std::vector<Run>& rk = runs[k];
      if (!rk.empty() && rk.back().dy == o.dy && rk.back().dx1 + 1 == o.dx) {
        rk.back().dx1 = o.dx;
      } else {
        rk.push_back({o.dy, o.dx, o.dx});
      }
    }
  }
  auto collides = [&](int cx, int cy, int k) {
    for (const Run& run : runs[k]) {
      const int y = cy + run.dy, x0 = cx + run.dx0, x1 = cx + run.dx1;
      // No obstacle in the run when the nearest one is farther from its middle cell than its ends are.
      const int mid = (x0 + x1) / 2, reach = std::max(mid - x0, x1 - mid);
      if (obstacles.inside(mid, y) && obstacles.distance(mid, y) > static_cast<float>(reach)) continue;
      for (int x = x0; x <= x1; ++x) {
        if (obstacles.inside(x, y) && obstacles.occupied(x, y)) return true;
      }
    }
    return false;
  };

  // Per heading of a mixed cell, and once for an open cell: 0 not looked at,
  // 1 free and reached, 2 in collision. A queue entry is cell * (K + 1) + k,
  // k = K for an open cell.
  const std::size_t kk = static_cast<std::size_t>(k_count);
  std::vector<uint8_t> state(cells * kk, 0), open_state(cells, 0);
  std::vector<uint8_t> cell_class(cells);
  for (int y = 0; y < world.height(); ++y) {
    for (int x = 0; x < world.width(); ++x) cell_class[world.index(x, y)] = classOf(x, y);
  }
  std::vector<std::size_t> queue;  // FIFO by a read position
  std::size_t head = 0;
  auto visitHeading = [&](std::size_t cell, int cx, int cy, int k) {
    uint8_t& st = state[cell * kk + static_cast<std::size_t>(k)];
    if (st != 0) return;
    if (collides(cx, cy, k)) {
      st = 2;
      return;
    }
    st = 1;
    queue.push_back(cell * (kk + 1) + static_cast<std::size_t>(k));
  };
  // Arrives at (cx, cy) with heading k; k < 0: any heading (from an open cell).
  auto arrive = [&](int cx, int cy, int k) {
    const std::size_t cell = world.index(cx, cy);
    switch (cell_class[cell]) {
      case kBlocked:
        return;
      case kOpen:
        if (!open_state[cell]) {
          open_state[cell] = 1;
          queue.push_back(cell * (kk + 1) + kk);
        }
        return;
      default:
        if (k >= 0) {
          visitHeading(cell, cx, cy, k);
        } else {
          for (int h = 0; h < k_count; ++h) visitHeading(cell, cx, cy, h);
        }
    }
  };
  const double turn = wheelchair_hw::normalizeAngle(start.theta);
  const int k0 = ((static_cast<int>(std::lround(turn / (2.0 * M_PI) * k_count)) % k_count) + k_count) % k_count;
  arrive(sx, sy, k0);
  for (int dk = 1; head == queue.size() && dk <= k_count / 2; ++dk) {  // the nearest heading that fits
    arrive(sx, sy, (k0 + dk) % k_count);
    if (head == queue.size()) arrive(sx, sy, (k0 - dk + k_count) % k_count);
  }
  while (head < queue.size()) {
    const std::size_t e = queue[head++];
    const std::size_t cell = e / (kk + 1);
    const int k = static_cast<int>(e % (kk + 1));
    const int cx = static_cast<int>(cell % world.width()), cy = static_cast<int>(cell / world.width());
    r.positions[cell] = 1;
    const bool open = k == k_count;
    if (!open && k_count > 1) {
      visitHeading(cell, cx, cy, (k + 1) % k_count);
      visitHeading(cell, cx, cy, (k + k_count - 1) % k_count);
    }
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx || dy) && world.inside(cx + dx, cy + dy)) arrive(cx + dx, cy + dy, open ? -1 : k);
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
