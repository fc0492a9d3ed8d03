#include "wheelchair_sim/ray_caster.h"

#include <cmath>
#include <limits>

namespace wheelchair_sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Jump through free space only when the nearest obstacle is this far (cells).
constexpr float kJumpDistance = 3.0f;
// A point in a cell is at most sqrt(2)/2 from its centre, and so is any point
// of an obstacle cell from that cell's centre: a jump of D - sqrt(2) never
// reaches an obstacle. 1.5 leaves a margin.
constexpr float kJumpMargin = 1.5f;
}  // namespace

double RayCaster::cast(double x, double y, double angle, double max_range) const {
  return castDirection(x, y, std::cos(angle), std::sin(angle), max_range);
}

double RayCaster::castDirection(double x, double y, double dx, double dy, double max_range) const {
  const ObstacleGrid& g = *grid_;
  const double inv_res = 1.0 / g.resolution();
  // Work in cell units: p(t) = (u0, v0) + t (dx, dy), t in cells.
  const double u0 = (x - g.originX()) * inv_res;
  const double v0 = (y - g.originY()) * inv_res;
  const double t_max = max_range * inv_res;
  const int w = g.width(), h = g.height();

  // Clip the ray to the grid's box; outside it there are no obstacles.
  double t = 0.0, t_exit = t_max;
  const double inv_dx = dx != 0.0 ? 1.0 / dx : kInf;
  const double inv_dy = dy != 0.0 ? 1.0 / dy : kInf;
  if (dx != 0.0) {
    double a = (0.0 - u0) * inv_dx, b = (w - u0) * inv_dx;
    if (a > b) std::swap(a, b);
    t = std::fmax(t, a);
    t_exit = std::fmin(t_exit, b);
  } else if (u0 < 0.0 || u0 >= w) {
    return kInf;
  }
  if (dy != 0.0) {
    double a = (0.0 - v0) * inv_dy, b = (h - v0) * inv_dy;
    if (a > b) std::swap(a, b);
    t = std::fmax(t, a);
    t_exit = std::fmin(t_exit, b);
  } else if (v0 < 0.0 || v0 >= h) {
    return kInf;
  }
  if (t > t_exit) return kInf;

  const int step_x = dx > 0.0 ? 1 : -1;
  const int step_y = dy > 0.0 ? 1 : -1;
  const double delta_x = std::fabs(inv_dx), delta_y = std::fabs(inv_dy);
  const uint8_t* occupied = g.occupiedCells().data();
  const float* distance = g.distances().data();

  int cx = 0, cy = 0;
  double next_x = kInf, next_y = kInf;
  // Places the walk at parameter t: its cell and the next boundary crossings.
  auto locate = [&](double at) {
    const double u = u0 + at * dx, v = v0 + at * dy;
    cx = static_cast<int>(std::floor(u));
    cy = static_cast<int>(std::floor(v));
    // On entry from outside, rounding may put us one cell past the edge.
    if (cx < 0) cx = 0;
    if (cx >= w) cx = w - 1;
    if (cy < 0) cy = 0;
    if (cy >= h) cy = h - 1;
    next_x = dx != 0.0 ? ((cx + (dx > 0.0 ? 1 : 0)) - u0) * inv_dx : kInf;
    next_y = dy != 0.0 ? ((cy + (dy > 0.0 ? 1 : 0)) - v0) * inv_dy : kInf;
  };
  locate(t);
  std::size_t i = static_cast<std::size_t>(cy) * w + cx;
  if (occupied[i]) return t * g.resolution();

  while (true) {
    const float d = distance[i];
    if (d >= kJumpDistance) {
      t += d - kJumpMargin;
      if (t >= t_exit) return kInf;
      locate(t);
      i = static_cast<std::size_t>(cy) * w + cx;
      continue;
    }
    // One cell of exact grid traversal.
    if (next_x < next_y) {
      t = next_x;
      next_x += delta_x;
      cx += step_x;
      if (cx < 0 || cx >= w) return kInf;
    } else {
      t = next_y;
      next_y += delta_y;
      cy += step_y;
      if (cy < 0 || cy >= h) return kInf;
    }
    if (t > t_exit) return kInf;
    i = static_cast<std::size_t>(cy) * w + cx;
    if (occupied[i]) return t * g.resolution();
  }
}

}  // namespace wheelchair_sim
