#include "wheelchair_nav/grid_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>

#include "grid_traversal.h"

namespace wheelchair_nav {

using wheelchair_hw::Pose2D;

namespace {

bool finite(const Pose2D& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }

struct Node {
  double f;
  double g;
  int32_t index;
};

// Lowest f first; on ties the deeper node, which reaches the goal sooner.
struct Later {
  bool operator()(const Node& a, const Node& b) const { return a.f > b.f || (a.f == b.f && a.g < b.g); }
};

struct Point {
  double x, y;
};

}  // namespace

GridPlanner::GridPlanner(Options options) : options_(options) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("GridPlanner: " + what); };
  if (!(options_.cost_weight >= 0.0) || !std::isfinite(options_.cost_weight)) {
    std::ostringstream s;
    s << "option cost_weight must be finite and >= 0 (got " << options_.cost_weight << ")";
    fail(s.str());
  }
  if (options_.lethal_cost < 1 || options_.lethal_cost > Costmap::kLethal) {
    fail("option lethal_cost must be in 1..254 (got " + std::to_string(options_.lethal_cost) + ")");
  }
  if (options_.unknown_cost < 0 || options_.unknown_cost > Costmap::kMaxInflated) {
    fail("option unknown_cost must be in 0..252 (got " + std::to_string(options_.unknown_cost) + ")");
  }
}

void GridPlanner::stepFactors(double factor[256]) const {
  for (int c = 0; c < 256; ++c) {
    if (c == Costmap::kUnknown) {
      factor[c] = options_.allow_unknown ? 1.0 + options_.cost_weight * options_.unknown_cost / 252.0 : -1.0;
    } else {
      factor[c] = c >= options_.lethal_cost ? -1.0 : 1.0 + options_.cost_weight * c / 252.0;
    }
  }
}

int GridPlanner::search(const Costmap& costmap, int32_t s_index, int32_t g_index, const double factor[256],
                        std::vector<double>& g, std::vector<int32_t>* parent) const {
  const std::vector<uint8_t>& costs = costmap.costs();
  const int w = costmap.width(), h = costmap.height();
  const double res = costmap.resolution();
  const bool astar = options_.algorithm == Algorithm::kAStar && g_index >= 0;
  const int gx = g_index >= 0 ? g_index % w : 0, gy = g_index >= 0 ? g_index / w : 0;
  auto heuristic = [&](int32_t i) {
    if (!astar) return 0.0;
    const int dx = std::abs(i % w - gx), dy = std::abs(i / w - gy);
    return res * (std::max(dx, dy) + (M_SQRT2 - 1.0) * std::min(dx, dy));
  };
  const std::size_t n = costs.size();
  g.assign(n, std::numeric_limits<double>::infinity());
  if (parent) parent->assign(n, -1);
  std::vector<uint8_t> closed(n, 0);
  std::priority_queue<Node, std::vector<Node>, Later> open;
  g[s_index] = 0.0;
  open.push({heuristic(s_index), 0.0, s_index});
  static const int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static const int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  int expanded = 0;
  while (!open.empty()) {
    const Node node = open.top();
    open.pop();
    const int32_t i = node.index;
    if (closed[i]) continue;
    closed[i] = 1;
    ++expanded;
    if (i == g_index) break;
    const int x = i % w, y = i / w;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const int32_t j = ny * w + nx;
      if (closed[j]) continue;
      const double f = factor[costs[j]];
      if (f < 0.0) continue;
      double step = res;
      if (k >= 4) {
        // No corner cutting: both side cells must be open.
        if (factor[costs[y * w + nx]] < 0.0 || factor[costs[ny * w + x]] < 0.0) continue;
        step = res * M_SQRT2;
      }
      const double candidate = g[i] + step * f;
      if (candidate < g[j]) {
        g[j] = candidate;
        if (parent) (*parent)[j] = i;
        open.push({candidate + heuristic(j), candidate, j});
      }
    }
  }
  return expanded;
}

std::vector<double> GridPlanner::costsFrom(const Costmap& costmap, const wheelchair_hw::Point2D& start) const {
  if (!std::isfinite(start.x) || !std::isfinite(start.y)) return {};
  int sx, sy;
  if (!costmap.worldToCell(start.x, start.y, sx, sy)) return {};
  double factor[256];
  stepFactors(factor);
  std::vector<double> g;
  search(costmap, static_cast<int32_t>(costmap.index(sx, sy)), -1, factor, g, nullptr);
  return g;
}

GridPlanner::Result GridPlanner::plan(const Costmap& costmap, const Pose2D& start, const Pose2D& goal) const {
  const auto t0 = std::chrono::steady_clock::now();
  Result result;
  auto fail = [&](const std::string& reason) {
    result.ok = false;
    result.reason = reason;
    result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
  };
  if (!finite(start)) return fail("start pose is not finite");
  if (!finite(goal)) return fail("goal pose is not finite");
  int sx, sy, gx, gy;
  if (!costmap.worldToCell(start.x, start.y, sx, sy)) return fail("start is outside the map");
  if (!costmap.worldToCell(goal.x, goal.y, gx, gy)) return fail("goal is outside the map");

  double factor[256];
  stepFactors(factor);
  const std::vector<uint8_t>& costs = costmap.costs();
  const int w = costmap.width();
  const double res = costmap.resolution();
  const int32_t s_index = static_cast<int32_t>(costmap.index(sx, sy));
  const int32_t g_index = static_cast<int32_t>(costmap.index(gx, gy));
  auto blocked = [&](const char* what, int32_t i) -> std::string {
    if (factor[costs[i]] >= 0.0) return "";
    if (costs[i] == Costmap::kUnknown) return std::string(what) + " is in unknown space (allow_unknown is off)";
    return std::string(what) + " is in an obstacle";
  };
  std::string why = blocked("start", s_index);
  if (why.empty()) why = blocked("goal", g_index);
  if (!why.empty()) return fail(why);

  std::vector<double> g;
  std::vector<int32_t> parent;
  result.expanded = search(costmap, s_index, g_index, factor, g, &parent);
  if (!std::isfinite(g[g_index])) return fail("no path: goal unreachable");
  result.cost = g[g_index];

  std::vector<int32_t> cells;
  for (int32_t i = g_index; i != -1; i = parent[i]) cells.push_back(i);
  std::reverse(cells.begin(), cells.end());

  // Shortcuts: from each kept cell, the farthest later cell in straight sight.
  std::vector<int32_t> kept;
  if (options_.smooth && cells.size() > 2) {
    auto sight = [&](std::size_t a, std::size_t b, uint8_t budget) {
      const double u0 = cells[a] % w + 0.5, v0 = cells[a] / w + 0.5;
      const double u1 = cells[b] % w + 0.5, v1 = cells[b] / w + 0.5;
      return !detail::traverseSegment(u0, v0, u1, v1, [&](int i, int j) {
        const uint8_t c = costs[static_cast<std::size_t>(j) * w + i];
        return factor[c] < 0.0 || c > budget;
      });
    };
    std::size_t a = 0;
    kept.push_back(cells[0]);
    while (a + 1 < cells.size()) {
      std::size_t b = a + 1;
      uint8_t budget = std::max(costs[cells[a]], costs[cells[b]]);
      while (b + 1 < cells.size()) {
        const uint8_t next_budget = std::max(budget, costs[cells[b + 1]]);
        if (!sight(a, b + 1, next_budget)) break;
        budget = next_budget;
        ++b;
      }
      kept.push_back(cells[b]);
      a = b;
    }
  } else {
    kept = cells;
  }

  // Waypoints: the start, the kept cells' centres, the goal.
  std::vector<Point> points{{start.x, start.y}};
  for (std::size_t k = 1; k + 1 < kept.size(); ++k) {
    double x, y;
    costmap.cellToWorld(kept[k] % w, kept[k] / w, x, y);
    points.push_back({x, y});
  }
  points.push_back({goal.x, goal.y});
  if (options_.smooth) {
    std::vector<Point> dense{points.front()};
    for (std::size_t k = 1; k < points.size(); ++k) {
      const Point& p = points[k - 1];
      const Point& q = points[k];
      const int steps = std::max(1, static_cast<int>(std::ceil(std::hypot(q.x - p.x, q.y - p.y) / res - 1e-9)));
      for (int s = 1; s <= steps; ++s) {
        const double t = static_cast<double>(s) / steps;
        dense.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
      }
    }
    points.swap(dense);
  }

  double heading = start.theta;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (k + 1 < points.size()) {
      const double dx = points[k + 1].x - points[k].x, dy = points[k + 1].y - points[k].y;
      if (dx != 0.0 || dy != 0.0) heading = std::atan2(dy, dx);
      result.length_m += std::hypot(dx, dy);
    } else {
      heading = goal.theta;
    }
    result.path.emplace_back(points[k].x, points[k].y, heading);
  }
  result.ok = true;
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace wheelchair_nav
