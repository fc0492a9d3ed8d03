#include "wheelchair_sim/obstacle_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace wheelchair_sim {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

// Felzenszwalb-Huttenlocher 1D squared distance transform of f (size n).
// "No obstacle" is a large finite value so that the parabola algebra stays exact.
constexpr double kFar = 1e20;

void distance1d(const double* f, int n, double* d, int* v, double* z) {
  const double inf = std::numeric_limits<double>::infinity();
  auto intersect = [&](int q, int p) {
    return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
  };
  int k = 0;
  v[0] = 0;
  z[0] = -inf;
  z[1] = inf;
  for (int q = 1; q < n; ++q) {
    double s = intersect(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = intersect(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}
}  // namespace

ObstacleGrid::ObstacleGrid(const wheelchair_hw::OccupancyGrid& grid, Unknown unknown, int8_t threshold)
    : width_(grid.width()),
      height_(grid.height()),
      resolution_(grid.resolution()),
      origin_x_(grid.originX()),
      origin_y_(grid.originY()) {
  occupied_.resize(grid.cells().size());
  const bool unknown_is_obstacle = unknown == Unknown::kObstacle;
  for (std::size_t i = 0; i < occupied_.size(); ++i) {
    const int8_t v = grid.cells()[i];
    occupied_[i] = v >= threshold || (v < 0 && unknown_is_obstacle) ? 1 : 0;
  }
  computeDistanceField();
}

ObstacleGrid::ObstacleGrid(int width, int height, double resolution, double origin_x, double origin_y,
                           std::vector<uint8_t> occupied)
    : width_(width),
      height_(height),
      resolution_(resolution),
      origin_x_(origin_x),
      origin_y_(origin_y),
      occupied_(std::move(occupied)) {
  if (width <= 0 || height <= 0 || occupied_.size() != static_cast<std::size_t>(width) * height) {
    throw std::invalid_argument("obstacle grid size does not match its cells");
  }
  computeDistanceField();
}

void ObstacleGrid::computeDistanceField() {
  const int n = std::max(width_, height_);
  std::vector<double> f(n), d(n), z(n + 1), squared(occupied_.size());
  std::vector<int> v(n);
  for (std::size_t i = 0; i < occupied_.size(); ++i) squared[i] = occupied_[i] ? 0.0 : kFar;
  // Columns, then rows, of the squared distance.
  for (int x = 0; x < width_; ++x) {
    for (int y = 0; y < height_; ++y) f[y] = squared[index(x, y)];
    distance1d(f.data(), height_, d.data(), v.data(), z.data());
    for (int y = 0; y < height_; ++y) squared[index(x, y)] = d[y];
  }
  distance_.assign(occupied_.size(), kInf);
  for (int y = 0; y < height_; ++y) {
    const double* row = &squared[index(0, y)];
    std::copy(row, row + width_, f.begin());
    distance1d(f.data(), width_, d.data(), v.data(), z.data());
    for (int x = 0; x < width_; ++x) {
      distance_[index(x, y)] = d[x] >= 0.5 * kFar ? kInf : static_cast<float>(std::sqrt(d[x]));
    }
  }
}

double ObstacleGrid::clearance(double x, double y) const {
  const int cx = static_cast<int>(std::floor((x - origin_x_) / resolution_));
  const int cy = static_cast<int>(std::floor((y - origin_y_) / resolution_));
  if (!inside(cx, cy)) return std::numeric_limits<double>::infinity();
  return distance(cx, cy) * resolution_;
}

bool ObstacleGrid::occupiedAt(double x, double y) const {
  const int cx = static_cast<int>(std::floor((x - origin_x_) / resolution_));
  const int cy = static_cast<int>(std::floor((y - origin_y_) / resolution_));
  return inside(cx, cy) && occupied(cx, cy);
}

}  // namespace wheelchair_sim
