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
// Back from cell-by-cell walking to jumping once obstacles are this far again.
constexpr float kResumeJumpDistance = 4.0f;

// Narrows [t_in, t_out] to where u0 + t * d lies in [0, n); false if never.
inline bool clipAxis(double u0, double d, int n, double& t_in, double& t_out) {
  if (d == 0.0) return u0 >= 0.0 && u0 < n;
  const double inv = 1.0 / d;
  double a = -u0 * inv, b = (n - u0) * inv;
  if (a > b) {
    const double tmp = a;
    a = b;
    b = tmp;
  }
  if (a > t_in) t_in = a;
  if (b < t_out) t_out = b;
  return true;
}

inline int clampCell(int c, int n) { return c < 0 ? 0 : (c >= n ? n - 1 : c); }
}  // namespace

RayCaster::RayCaster(const ObstacleGrid& grid)
    : grid_(&grid),
      occupied_(grid.occupiedCells().data()),
      distance_(grid.distances().data()),
      width_(grid.width()),
      height_(grid.height()),
      inv_resolution_(1.0 / grid.resolution()),
      resolution_(grid.resolution()),
      origin_x_(grid.originX()),
      origin_y_(grid.originY()) {}

double RayCaster::cast(double x, double y, double angle, double max_range) const {
  return castDirection(x, y, std::cos(angle), std::sin(angle), max_range);
}

double RayCaster::castDirection(double x, double y, double dx, double dy, double max_range) const {
  const double u0 = (x - origin_x_) * inv_resolution_, v0 = (y - origin_y_) * inv_resolution_;
  const double t_max = max_range * inv_resolution_;
  const bool inside = u0 >= 0.0 && v0 >= 0.0 && u0 < width_ && v0 < height_;
  const double t = inside ? castInside(u0, v0, dx, dy, t_max) : castClipped(u0, v0, dx, dy, t_max);
  return t * resolution_;
}

void RayCaster::castFan(double x, double y, const double* dir_x, const double* dir_y, int n, double max_range,
                        double* out) const {
  const double u0 = (x - origin_x_) * inv_resolution_, v0 = (y - origin_y_) * inv_resolution_;
  const double t_max = max_range * inv_resolution_;
  if (u0 >= 0.0 && v0 >= 0.0 && u0 < width_ && v0 < height_) {
    for (int k = 0; k < n; ++k) out[k] = castInside(u0, v0, dir_x[k], dir_y[k], t_max) * resolution_;
  } else {
    for (int k = 0; k < n; ++k) out[k] = castClipped(u0, v0, dir_x[k], dir_y[k], t_max) * resolution_;
  }
}

double RayCaster::castClipped(double u0, double v0, double dx, double dy, double t_max) const {
  double t = 0.0, t_exit = t_max;
  if (!clipAxis(u0, dx, width_, t, t_exit) || !clipAxis(v0, dy, height_, t, t_exit) || t > t_exit) return kInf;
  // Rounding may land a hair beyond the edge on entry.
  const int cx = clampCell(static_cast<int>(std::floor(u0 + t * dx)), width_);
  const int cy = clampCell(static_cast<int>(std::floor(v0 + t * dy)), height_);
  if (occupied_[static_cast<std::size_t>(cy) * width_ + cx]) return t;
  return walk(u0, v0, dx, dy, t, cx, cy, t_exit);
}

double RayCaster::castInside(double u0, double v0, double dx, double dy, double t_max) const {
  const int cx = static_cast<int>(u0), cy = static_cast<int>(v0);
  if (occupied_[static_cast<std::size_t>(cy) * width_ + cx]) return 0.0;
  return walk(u0, v0, dx, dy, 0.0, cx, cy, t_max);
}

double RayCaster::walk(double u0, double v0, double dx, double dy, double t, int cx, int cy, double t_max) const {
  const int w = width_, h = height_;
  std::size_t i = static_cast<std::size_t>(cy) * w + cx;
  while (true) {
    // Free space: jump by the distance field while the nearest obstacle is far.
    // Leaving the grid ends the ray (truncation maps (-1, 0) to cell 0, which
    // only costs one more jump: the ray cannot come back in).
    float d;
    while ((d = distance_[i]) >= kJumpDistance) {
      t += d - kJumpMargin;
      if (t >= t_max) return kInf;
      cx = static_cast<int>(u0 + t * dx);
      cy = static_cast<int>(v0 + t * dy);
      if (static_cast<unsigned>(cx) >= static_cast<unsigned>(w) ||
          static_cast<unsigned>(cy) >= static_cast<unsigned>(h)) {
        return kInf;
      }
      i = static_cast<std::size_t>(cy) * w + cx;
    }
    // Near obstacles: exact cell-by-cell traversal from the current cell.
    const int step_x = dx > 0.0 ? 1 : -1, step_y = dy > 0.0 ? 1 : -1;
    const double inv_dx = 1.0 / dx, inv_dy = 1.0 / dy;  // ±inf on an axis is fine
    double next_x = dx != 0.0 ? ((cx + (dx > 0.0 ? 1 : 0)) - u0) * inv_dx : kInf;
    double next_y = dy != 0.0 ? ((cy + (dy > 0.0 ? 1 : 0)) - v0) * inv_dy : kInf;
    const double delta_x = std::fabs(inv_dx), delta_y = std::fabs(inv_dy);
    do {
      if (next_x < next_y) {
        t = next_x;
        next_x += delta_x;
        cx += step_x;
        if (static_cast<unsigned>(cx) >= static_cast<unsigned>(w)) return kInf;
      } else {
        t = next_y;
        next_y += delta_y;
        cy += step_y;
        if (static_cast<unsigned>(cy) >= static_cast<unsigned>(h)) return kInf;
      }
      if (t > t_max) return kInf;
      i = static_cast<std::size_t>(cy) * w + cx;
      if (occupied_[i]) return t;
    } while (distance_[i] < kResumeJumpDistance);
  }
}

}  // namespace wheelchair_sim
