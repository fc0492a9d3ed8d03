#pragma once

#include <cmath>
#include <cstdlib>
#include <limits>

namespace slam_plugins {

// Exact grid traversal of a segment (Amanatides & Woo 1987): every cell the
// segment from (x0, y0) to (x1, y1) passes through, in order, each once.
// Coordinates are in cell units (a point p in metres is p / resolution), so
// cell (i, j) spans [i, i+1) x [j, j+1). The walk always ends in the cell of
// (x1, y1), whatever rounding does at cell corners.
//
// visit(int cx, int cy) is called for every cell from the start cell to the
// end cell; with include_end = false the end cell is left out.
// Returns the number of cells visited.
template <typename Visit>
int traceGridRay(double x0, double y0, double x1, double y1, bool include_end, Visit&& visit) {
  int ix = static_cast<int>(std::floor(x0)), iy = static_cast<int>(std::floor(y0));
  const int ex = static_cast<int>(std::floor(x1)), ey = static_cast<int>(std::floor(y1));
  const double dx = x1 - x0, dy = y1 - y0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  const double delta_x = dx != 0.0 ? 1.0 / std::fabs(dx) : kInf;
  const double delta_y = dy != 0.0 ? 1.0 / std::fabs(dy) : kInf;
  // Parameter t in [0, 1] along the segment at which the next x (y) cell border is crossed.
  double t_x = dx > 0 ? (ix + 1 - x0) * delta_x : (dx < 0 ? (x0 - ix) * delta_x : kInf);
  double t_y = dy > 0 ? (iy + 1 - y0) * delta_y : (dy < 0 ? (y0 - iy) * delta_y : kInf);
  const int steps = std::abs(ex - ix) + std::abs(ey - iy);
  const int cells = include_end ? steps + 1 : steps;
  for (int k = 0; k < cells; ++k) {
    visit(ix, iy);
    if (k == steps) break;
    // Step along the axis whose border comes first, but never past the end cell.
    const bool x_first = (t_x < t_y && ix != ex) || iy == ey;
    if (x_first) {
      ix += step_x;
      t_x += delta_x;
    } else {
      iy += step_y;
      t_y += delta_y;
    }
  }
  return cells;
}

}  // namespace slam_plugins
