#include "wheelchair_sim/log_world_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "wheelchair_sim/obstacle_grid.h"

namespace wheelchair_sim {

// How the defaults were chosen, on the four radish corrected logs at 5 cm.
// "agree": logged beams (below max_range) that a RayCaster in the built map
// reproduces within 15 cm; "escape": rays cast every degree from every logged
// pose that leave the map without hitting anything.
//
//                                 intel          aces          fr079          csail
//                            agree escape   agree escape   agree escape   agree escape
//   defaults                 90.1% 0.006%   85.0% 0.73%    84.8% 0.040%   84.9% 0.42%
//   closing_radius 0         90.2% 0.027%   85.2% 1.07%    84.8% 0.046%   85.3% 0.47%
//   closing_radius 2         89.6% 0.004%   84.5% 0.63%    83.8% 0.037%   84.3% 0.37%
//   no_return_free_range 8   88.9% 0.042%   84.9% 0.96%    83.2% 1.0%     83.6% 1.25%
//   occupied_ratio 0.2       89.2% 0.003%   83.2% 0.65%    83.7% 0.017%   83.9% 0.37%
//   occupied_ratio 0.3       90.4% 0.014%   85.9% 0.96%    84.8% 0.055%   84.9% 0.54%
//   min_hits 2               90.0% 0.14%    82.9% 3.1%     84.8% 0.074%   84.4% 1.4%
//
// Closing with radius 1 cuts the escapes of intel by a factor of 4 and of
// aces by a third for at most 0.4 points of agreement; radius 2 closes 20 cm
// openings and costs more agreement for little gain. The remaining escapes
// leave through open doors into rooms the laser never looked into (no wall
// was seen there, so there is nothing to close) and through windows.

namespace {

// Exact grid traversal (Amanatides & Woo) in cell units from (u0, v0) to
// (u1, v1): calls visit(cx, cy, last) for every cell the segment crosses, in
// order; last is true for the cell holding (u1, v1). It takes exactly
// |ex - cx| + |ey - cy| steps, so rounding can never run past the end cell.
template <class Visit>
void traverse(double u0, double v0, double u1, double v1, Visit&& visit) {
  int cx = static_cast<int>(std::floor(u0));
  int cy = static_cast<int>(std::floor(v0));
  const int ex = static_cast<int>(std::floor(u1));
  const int ey = static_cast<int>(std::floor(v1));
  const double dx = u1 - u0, dy = v1 - v0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int step_x = dx > 0.0 ? 1 : -1;
  const int step_y = dy > 0.0 ? 1 : -1;
  const double delta_x = dx != 0.0 ? std::fabs(1.0 / dx) : kInf;
  const double delta_y = dy != 0.0 ? std::fabs(1.0 / dy) : kInf;
  double next_x = dx != 0.0 ? ((cx + (dx > 0.0 ? 1 : 0)) - u0) / dx : kInf;
  double next_y = dy != 0.0 ? ((cy + (dy > 0.0 ? 1 : 0)) - v0) / dy : kInf;
  const int steps = std::abs(ex - cx) + std::abs(ey - cy);
  for (int k = 0; k < steps; ++k) {
    visit(cx, cy, false);
    const bool x_done = cx == ex, y_done = cy == ey;
    if (y_done || (!x_done && next_x < next_y)) {
      cx += step_x;
      next_x += delta_x;
    } else {
      cy += step_y;
      next_y += delta_y;
    }
  }
  visit(cx, cy, true);
}

// Running max (dilate) or min (erode) over a window of 2 r + 1 along one
// axis; `outside` is the value of cells beyond the ends.
void filterLine(const uint8_t* in, uint8_t* out, int n, std::size_t stride, int r, bool dilate, uint8_t outside) {
  for (int i = 0; i < n; ++i) {
    uint8_t v = dilate ? 0 : 1;
    for (int j = i - r; j <= i + r; ++j) {
      const uint8_t c = (j < 0 || j >= n) ? outside : in[static_cast<std::size_t>(j) * stride];
      v = dilate ? std::max(v, c) : std::min(v, c);
    }
    out[static_cast<std::size_t>(i) * stride] = v;
  }
}

std::vector<uint8_t> filter(const std::vector<uint8_t>& cells, int w, int h, int r, bool dilate) {
  // The square window is separable: rows, then columns.
  const uint8_t outside = dilate ? 0 : 1;
  std::vector<uint8_t> rows(cells.size()), out(cells.size());
  for (int y = 0; y < h; ++y) {
    const std::size_t at = static_cast<std::size_t>(y) * w;
    filterLine(&cells[at], &rows[at], w, 1, r, dilate, outside);
  }
  for (int x = 0; x < w; ++x) filterLine(&rows[x], &out[x], h, static_cast<std::size_t>(w), r, dilate, outside);
  return out;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("LogWorldBuilder::Options: " + what);
}

}  // namespace

LogWorldBuilder::LogWorldBuilder(const Options& o) : options_(o) {
  require(std::isfinite(o.resolution) && o.resolution > 0.0, "resolution must be > 0");
  require(std::isfinite(o.min_range) && o.min_range >= 0.0, "min_range must be >= 0");
  require(std::isfinite(o.max_range) && o.max_range > o.min_range, "max_range must be finite and > min_range");
  require(std::isfinite(o.no_return_free_range) && o.no_return_free_range >= 0.0,
          "no_return_free_range must be >= 0");
  require(std::isfinite(o.margin) && o.margin >= 0.0, "margin must be >= 0");
  require(o.occupied_ratio > 0.0 && o.occupied_ratio <= 1.0, "occupied_ratio must be in (0, 1]");
  require(o.free_ratio > 0.0 && o.free_ratio <= o.occupied_ratio, "free_ratio must be in (0, occupied_ratio]");
  require(o.min_hits >= 1, "min_hits must be >= 1");
  require(o.closing_radius >= 0 && o.closing_radius <= 100, "closing_radius must be in [0, 100]");
  require(std::isfinite(o.start_clearance) && o.start_clearance >= 0.0, "start_clearance must be >= 0");
  require(o.max_cells > 0, "max_cells must be > 0");
}

std::vector<uint8_t> LogWorldBuilder::close(const std::vector<uint8_t>& cells, int width, int height, int radius) {
  if (width <= 0 || height <= 0 || cells.size() != static_cast<std::size_t>(width) * height) {
    throw std::invalid_argument("LogWorldBuilder::close: image size does not match its cells");
  }
  std::vector<uint8_t> binary(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) binary[i] = cells[i] != 0 ? 1 : 0;
  if (radius <= 0) return binary;
  return filter(filter(binary, width, height, radius, true), width, height, radius, false);
}

LogWorldBuilder::Result LogWorldBuilder::build(const std::vector<CarmenLog::Scan>& scans) const {
  const Options& o = options_;
  Result result;

  // Calls beam(x0, y0, x1, y1, has_endpoint) for every usable beam.
  auto forEachBeam = [&](auto&& beam) {
    for (const CarmenLog::Scan& s : scans) {
      for (std::size_t i = 0; i < s.ranges.size(); ++i) {
        const double r = s.ranges[i];
        const bool no_return = r >= o.max_range;
        if (r <= o.min_range || (no_return && o.no_return_free_range <= 0.0)) continue;
        const double length = no_return ? o.no_return_free_range : r;
        const double a = s.pose.theta + s.angle(i);
        beam(s.pose.x, s.pose.y, s.pose.x + length * std::cos(a), s.pose.y + length * std::sin(a), !no_return);
      }
    }
  };

  // Pass 1: the extent of the poses and beams.
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x;
  auto extend = [&](double x, double y) {
    min_x = std::min(min_x, x);
    min_y = std::min(min_y, y);
    max_x = std::max(max_x, x);
    max_y = std::max(max_y, y);
  };
  for (const CarmenLog::Scan& s : scans) {
    bool used = false;
    for (float r : s.ranges) {
      if (r <= o.min_range) {
        ++result.beams_invalid;
      } else if (r >= o.max_range) {
        ++result.beams_no_return;
        used = used || o.no_return_free_range > 0.0;
      } else {
        ++result.beams_hit;
        used = true;
      }
    }
    if (used) {
      ++result.scans_used;
      extend(s.pose.x, s.pose.y);
    }
  }
  if (result.scans_used == 0) throw std::invalid_argument("no scan has a usable beam");
  forEachBeam([&](double, double, double x1, double y1, bool) { extend(x1, y1); });
  result.min_x = min_x;
  result.min_y = min_y;
  result.max_x = max_x;
  result.max_y = max_y;

  // The grid, its origin on a multiple of the resolution.
  const double res = o.resolution;
  const double origin_x = std::floor((min_x - o.margin) / res) * res;
  const double origin_y = std::floor((min_y - o.margin) / res) * res;
  // Up to the cell that holds max + margin.
  const double cells_x = std::floor((max_x + o.margin - origin_x) / res) + 1.0;
  const double cells_y = std::floor((max_y + o.margin - origin_y) / res) + 1.0;
  if (cells_x * cells_y > static_cast<double>(o.max_cells)) {
    throw std::runtime_error("the map would have " + std::to_string(static_cast<long long>(cells_x)) + " x " +
                             std::to_string(static_cast<long long>(cells_y)) + " cells, more than max_cells (" +
                             std::to_string(o.max_cells) + "): bad poses or resolution?");
  }
  const int w = static_cast<int>(cells_x), h = static_cast<int>(cells_y);

  // Pass 2: hits and misses.
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<uint32_t> hits(n, 0), misses(n, 0);
  const double inv_res = 1.0 / res;
  forEachBeam([&](double x0, double y0, double x1, double y1, bool has_endpoint) {
    traverse((x0 - origin_x) * inv_res, (y0 - origin_y) * inv_res, (x1 - origin_x) * inv_res,
             (y1 - origin_y) * inv_res, [&](int cx, int cy, bool last) {
               const std::size_t i = static_cast<std::size_t>(cy) * w + cx;
               if (last && has_endpoint) {
                 ++hits[i];
               } else {
                 ++misses[i];
               }
             });
  });

  // Classify, then close the walls.
  wheelchair_hw::OccupancyGrid grid(w, h, res, origin_x, origin_y, wheelchair_hw::OccupancyGrid::kUnknown);
  std::vector<uint8_t> occupied(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const double total = static_cast<double>(hits[i]) + misses[i];
    if (total == 0.0) continue;
    const double ratio = hits[i] / total;
    if (hits[i] >= static_cast<uint32_t>(o.min_hits) && ratio >= o.occupied_ratio) {
      occupied[i] = 1;
    } else if (misses[i] > 0 && ratio < o.free_ratio) {
      grid.cells()[i] = wheelchair_hw::OccupancyGrid::kFree;
    }
  }
  const std::vector<uint8_t> closed = close(occupied, w, h, o.closing_radius);
  for (std::size_t i = 0; i < n; ++i) {
    if (!closed[i]) continue;
    grid.cells()[i] = wheelchair_hw::OccupancyGrid::kOccupied;
    ++result.occupied_cells;
    if (!occupied[i]) ++result.closed_cells;
  }
  for (int8_t v : grid.cells()) result.free_cells += v == wheelchair_hw::OccupancyGrid::kFree ? 1 : 0;

  // Start: the first scan pose in a free cell with enough clearance.
  const ObstacleGrid obstacles(grid);
  double best = -1.0;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const wheelchair_hw::Pose2D& p = scans[k].pose;
    int cx = 0, cy = 0;
    if (!grid.cellOf(p.x, p.y, cx, cy) || grid.at(cx, cy) != wheelchair_hw::OccupancyGrid::kFree) continue;
    const double clearance = obstacles.clearance(p.x, p.y);
    if (clearance > best) {
      best = clearance;
      result.has_start = true;
      result.start = {p.x, p.y, wheelchair_hw::normalizeAngle(p.theta)};
      result.start_scan = k;
      result.start_clearance = clearance;
    }
    if (clearance >= o.start_clearance) break;
  }
  result.grid = std::move(grid);
  return result;
}

}  // namespace wheelchair_sim
