#include "wheelchair_nav/frontier_search.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace wheelchair_nav {

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("FrontierSearch: " + what); }

void checkScale(const char* name, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) {
    std::ostringstream s;
    s << "option " << name << " must be finite and >= 0 (got " << v << ")";
    fail(s.str());
  }
}

constexpr int kDx4[4] = {1, -1, 0, 0};
constexpr int kDy4[4] = {0, 0, 1, -1};
constexpr int kDx8[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy8[8] = {0, 0, 1, -1, 1, -1, 1, -1};

}  // namespace

FrontierSearch::FrontierSearch(Options options) : options_(options) {
  if (options_.occupied_threshold < 1 || options_.occupied_threshold > 100) {
    fail("option occupied_threshold must be in 1..100 (got " + std::to_string(options_.occupied_threshold) + ")");
  }
  checkScale("min_frontier_size", options_.min_frontier_size);
  checkScale("potential_scale", options_.potential_scale);
  checkScale("gain_scale", options_.gain_scale);
}

std::vector<FrontierSearch::Frontier> FrontierSearch::search(const OccupancyGrid& map, const Pose2D& robot) const {
  const int w = map.width(), h = map.height();
  const std::vector<int8_t>& cells = map.cells();
  if (w <= 0 || h <= 0 || cells.empty()) fail("the map is empty");
  if (cells.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h)) fail("map size does not match its cells");
  const double res = map.resolution();
  if (!(res > 0.0) || !std::isfinite(res)) fail("map resolution must be positive");
  if (!std::isfinite(robot.x) || !std::isfinite(robot.y) || !std::isfinite(robot.theta)) {
    fail("robot pose is not finite");
  }
  const double u = (robot.x - map.originX()) / res, v = (robot.y - map.originY()) / res;
  if (!(u >= 0.0 && v >= 0.0 && u < w && v < h)) {
    std::ostringstream s;
    s << "robot pose (" << robot.x << ", " << robot.y << ") is outside the map";
    fail(s.str());
  }
  const int rx = std::min(static_cast<int>(u), w - 1), ry = std::min(static_cast<int>(v), h - 1);

  const int threshold = options_.occupied_threshold;
  auto free = [&](std::size_t i) { return cells[i] >= 0 && cells[i] < threshold; };
  auto frontierCell = [&](int x, int y) {
    if (cells[map.index(x, y)] >= 0) return false;
    for (int k = 0; k < 4; ++k) {
      const int nx = x + kDx4[k], ny = y + kDy4[k];
      if (map.inside(nx, ny) && free(map.index(nx, ny))) return true;
    }
    return false;
  };

  const std::size_t n = cells.size();
  std::vector<uint8_t> visited(n, 0);
  std::deque<int32_t> queue;
  // The robot's cell, or the nearest free one.
  int32_t start = static_cast<int32_t>(map.index(rx, ry));
  if (!free(start)) {
    queue.push_back(start);
    visited[start] = 1;
    start = -1;
    while (!queue.empty() && start < 0) {
      const int32_t i = queue.front();
      queue.pop_front();
      for (int k = 0; k < 8; ++k) {
        const int nx = i % w + kDx8[k], ny = i / w + kDy8[k];
        if (!map.inside(nx, ny)) continue;
        const int32_t j = static_cast<int32_t>(map.index(nx, ny));
        if (visited[j]) continue;
        if (free(j)) {
          start = j;
          break;
        }
        visited[j] = 1;
        queue.push_back(j);
      }
    }
    if (start < 0) return {};
    std::fill(visited.begin(), visited.end(), 0);
    queue.clear();
  }

  std::vector<uint8_t> flagged(n, 0);
  std::vector<Frontier> frontiers;
  // Steps from the start through free cells (the search is breadth-first, so
  // a frontier's first cell reached is its nearest along the way).
  std::vector<int32_t> steps(n, 0);
  auto build = [&](int32_t seed, int32_t from) {
    Frontier f;
    f.path_distance = (steps[from] + 1) * res;
    f.min_distance = std::numeric_limits<double>::infinity();
    double sum_x = 0.0, sum_y = 0.0;
    std::deque<int32_t> cluster{seed};
    flagged[seed] = 1;
    while (!cluster.empty()) {
      const int32_t i = cluster.front();
      cluster.pop_front();
      const int x = i % w, y = i / w;
      const Point2D p{map.centreX(x), map.centreY(y)};
      f.points.push_back(p);
      sum_x += p.x;
      sum_y += p.y;
      const double d = std::hypot(p.x - robot.x, p.y - robot.y);
      if (d < f.min_distance) {
        f.min_distance = d;
        f.nearest = p;
      }
      for (int k = 0; k < 8; ++k) {
        const int nx = x + kDx8[k], ny = y + kDy8[k];
        if (!map.inside(nx, ny)) continue;
        const int32_t j = static_cast<int32_t>(map.index(nx, ny));
        if (!flagged[j] && frontierCell(nx, ny)) {
          flagged[j] = 1;
          cluster.push_back(j);
        }
      }
    }
    f.size = static_cast<int>(f.points.size());
    f.size_m = f.size * res;
    f.centroid = {sum_x / f.size, sum_y / f.size};
    if (f.size_m + 1e-9 < options_.min_frontier_size) return;
    const double distance = options_.path_distance ? f.path_distance : f.min_distance;
    f.cost = cost(distance, f.size_m);
    frontiers.push_back(std::move(f));
  };

  queue.push_back(start);
  visited[start] = 1;
  while (!queue.empty()) {
    const int32_t i = queue.front();
    queue.pop_front();
    for (int k = 0; k < 4; ++k) {
      const int nx = i % w + kDx4[k], ny = i / w + kDy4[k];
      if (!map.inside(nx, ny)) continue;
      const int32_t j = static_cast<int32_t>(map.index(nx, ny));
      if (free(j)) {
        if (!visited[j]) {
          visited[j] = 1;
          steps[j] = steps[i] + 1;
          queue.push_back(j);
        }
      } else if (!flagged[j] && frontierCell(nx, ny)) {
        build(j, i);
      }
    }
  }
  std::stable_sort(frontiers.begin(), frontiers.end(),
                   [](const Frontier& a, const Frontier& b) { return a.cost < b.cost; });
  return frontiers;
}

}  // namespace wheelchair_nav
