#pragma once

// Internal helpers shared by the costmap and the grid planner. Coordinates are
// in cells: cell (i, j) spans [i, i + 1) x [j, j + 1).

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace wheelchair_nav {
namespace detail {

// Visits every cell the segment (u0, v0)-(u1, v1) passes through, in order from
// the start cell to the end cell (Amanatides & Woo), until visit(i, j) returns
// true; then returns true. Never leaves the box spanned by the two end cells.
// The coordinates must be finite and well inside the int range.
template <typename Visit>
bool traverseSegment(double u0, double v0, double u1, double v1, Visit&& visit) {
  int i = static_cast<int>(std::floor(u0));
  int j = static_cast<int>(std::floor(v0));
  const int i_end = static_cast<int>(std::floor(u1));
  const int j_end = static_cast<int>(std::floor(v1));
  if (visit(i, j)) return true;
  const double inf = std::numeric_limits<double>::infinity();
  const double du = u1 - u0, dv = v1 - v0;
  const int step_i = i_end >= i ? 1 : -1;
  const int step_j = j_end >= j ? 1 : -1;
  const double t_delta_u = du != 0.0 ? 1.0 / std::abs(du) : inf;
  const double t_delta_v = dv != 0.0 ? 1.0 / std::abs(dv) : inf;
  double t_max_u = du != 0.0 ? (step_i > 0 ? (i + 1 - u0) : (u0 - i)) * t_delta_u : inf;
  double t_max_v = dv != 0.0 ? (step_j > 0 ? (j + 1 - v0) : (v0 - j)) * t_delta_v : inf;
  for (int n = std::abs(i_end - i) + std::abs(j_end - j); n > 0; --n) {
    bool along_u;
    if (i == i_end) {
      along_u = false;
    } else if (j == j_end) {
      along_u = true;
    } else {
      along_u = t_max_u < t_max_v;
    }
    if (along_u) {
      i += step_i;
      t_max_u += t_delta_u;
    } else {
      j += step_j;
      t_max_v += t_delta_v;
    }
    if (visit(i, j)) return true;
  }
  return false;
}

// Clips a segment to the box [0, w] x [0, h] (Liang & Barsky); false when it
// misses the box.
inline bool clipSegment(double& u0, double& v0, double& u1, double& v1, double w, double h) {
  double t0 = 0.0, t1 = 1.0;
  const double du = u1 - u0, dv = v1 - v0;
  const double p[4] = {-du, du, -dv, dv};
  const double q[4] = {u0, w - u0, v0, h - v0};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  const double a_u = u0 + t0 * du, a_v = v0 + t0 * dv;
  u1 = u0 + t1 * du;
  v1 = v0 + t1 * dv;
  u0 = a_u;
  v0 = a_v;
  return true;
}

}  // namespace detail
}  // namespace wheelchair_nav
