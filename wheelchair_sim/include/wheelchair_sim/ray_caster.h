#pragma once

#include "wheelchair_sim/obstacle_grid.h"

namespace wheelchair_sim {

// Casts rays through an obstacle grid. Free space is crossed in jumps read
// from the distance field; near obstacles it walks cell by cell (exact grid
// traversal), so a range is the exact distance to the boundary of the first
// obstacle cell the ray enters.
class RayCaster {
 public:
  explicit RayCaster(const ObstacleGrid& grid);

  // Distance (m) from (x, y) along `angle` to the first obstacle, or +inf when
  // none lies within max_range. A ray starting inside an obstacle returns 0.
  double cast(double x, double y, double angle, double max_range) const;
  // Same, with a unit direction.
  double castDirection(double x, double y, double dir_x, double dir_y, double max_range) const;
  // n rays from one origin (unit directions); ranges (m) into out.
  void castFan(double x, double y, const double* dir_x, const double* dir_y, int n, double max_range,
               double* out) const;

  const ObstacleGrid& grid() const { return *grid_; }

 private:
  // Origin (u0, v0) in cell units, inside the grid; t_max in cells.
  double castInside(double u0, double v0, double dx, double dy, double t_max) const;
  // Any origin: clips the ray to the grid first.
  double castClipped(double u0, double v0, double dx, double dy, double t_max) const;
  // Exact traversal from parameter t (the point lies in cell cx, cy).
  double walk(double u0, double v0, double dx, double dy, double t, int cx, int cy, double t_max) const;

  const ObstacleGrid* grid_;
  const uint8_t* occupied_;
  const float* distance_;
  int width_, height_;
  double inv_resolution_, resolution_, origin_x_, origin_y_;
};

}  // namespace wheelchair_sim
