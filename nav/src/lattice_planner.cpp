#include "wheelchair_nav/lattice_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "grid_traversal.h"

namespace wheelchair_nav {

using wheelchair_hw::Pose2D;

namespace {

constexpr int kHeadings = 16;
// The 16 lattice directions in cells; a forward move goes from cell centre to cell centre.
constexpr int kDx[kHeadings] = {1, 2, 1, 1, 0, -1, -1, -2, -1, -2, -1, -1, 0, 1, 1, 2};
constexpr int kDy[kHeadings] = {0, 1, 1, 2, 1, 2, 1, 1, 0, -1, -1, -2, -1, -2, -1, -1};

double headingOf(int k) { return std::atan2(kDy[k], kDx[k]); }

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

bool finite(const Pose2D& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }

struct Open {
  float f;
  float g;
  int32_t node;
};

// Lowest f first; on ties the deeper node.
struct Later {
  bool operator()(const Open& a, const Open& b) const { return a.f > b.f || (a.f == b.f && a.g < b.g); }
};

// Flags of a lattice state's memoised checks.
enum : uint8_t { kFitChecked = 1, kFits = 2, kTurnChecked = 4, kTurnFree = 8 };

struct Node {
  uint32_t state;
  float g;
  int32_t parent;
  uint8_t flags;
  bool closed;
};

}  // namespace

LatticePlanner::LatticePlanner(Options options) : options_(options) {
  const Options& o = options_;
  auto fail = [](const std::string& what) { throw std::invalid_argument("LatticePlanner: " + what); };
  if (!(o.cost_weight >= 0.0) || !std::isfinite(o.cost_weight)) fail("cost_weight must be finite and >= 0");
  if (o.unknown_cost < 0 || o.unknown_cost > Costmap::kMaxInflated) fail("unknown_cost must be in 0..252");
  if (!(o.rotation_cost_m >= 0.0) || !std::isfinite(o.rotation_cost_m)) fail("rotation_cost_m must be finite and >= 0");
  if (!(o.time_limit_s > 0.0)) fail("time_limit_s must be > 0");
  if (!(o.heuristic_weight >= 1.0) || !std::isfinite(o.heuristic_weight)) fail("heuristic_weight must be finite and >= 1");
  if (!(o.max_segment_m > 0.0)) fail("max_segment_m must be > 0");
  if (!(o.max_straight_start_m >= 0.0)) fail("max_straight_start_m must be >= 0");
  if (!(o.spot_turn_rad >= 0.0)) fail("spot_turn_rad must be >= 0");
  if (!(o.waypoint_spacing_m > 0.0)) fail("waypoint_spacing_m must be > 0");
}

bool LatticePlanner::turnFree(const Costmap& costmap, double x, double y, double from, double to) {
  const double turn = wheelchair_hw::normalizeAngle(to - from);
  const int steps = std::max(1, static_cast<int>(std::ceil(std::fabs(turn) / (3.0 * M_PI / 180.0))));
  for (int s = 0; s <= steps; ++s) {
    if (costmap.footprintInCollision({x, y, from + turn * s / steps})) return false;
  }
  return true;
}

LatticePlanner::Result LatticePlanner::plan(const Costmap& costmap, const Pose2D& start, const Pose2D& goal) const {
  const double t0 = now();
  const Options& o = options_;
  Result r;
  auto fail = [&](const std::string& why) {
    r.ok = false;
    r.reason = why;
    r.path.clear();
    r.time_s = now() - t0;
    return r;
  };
  if (!finite(start)) return fail("start pose is not finite");
  if (!finite(goal)) return fail("goal pose is not finite");
  int sx = 0, sy = 0, gx = 0, gy = 0;
  if (!costmap.worldToCell(start.x, start.y, sx, sy)) return fail("start is outside the map");
  if (!costmap.worldToCell(goal.x, goal.y, gx, gy)) return fail("goal is outside the map");
  if (costmap.footprintInCollision(goal)) return fail("goal is in an obstacle (the footprint does not fit there)");

  const int w = costmap.width(), h = costmap.height();
  const double res = costmap.resolution();
  const std::vector<uint8_t>& costs = costmap.costs();
  const int32_t s_cell = static_cast<int32_t>(costmap.index(sx, sy));
  const int32_t g_cell = static_cast<int32_t>(costmap.index(gx, gy));
  // Step factor per cost value; negative where the chair's centre may not be.
  double factor[256];
  for (int c = 0; c < 256; ++c) {
    if (c == Costmap::kUnknown) {
      factor[c] = o.allow_unknown ? 1.0 + o.cost_weight * o.unknown_cost / 252.0 : -1.0;
    } else {
      factor[c] = c >= Costmap::kInscribed ? -1.0 : 1.0 + o.cost_weight * c / 252.0;
    }
  }
  auto cellFactor = [&](int32_t i) { return i == s_cell ? std::max(1.0, factor[costs[i]]) : factor[costs[i]]; };
  if (factor[costs[g_cell]] < 0.0) {
    return fail(costs[g_cell] == Costmap::kUnknown ? "goal is in unknown space" : "goal is too close to obstacles");
  }

  // The heuristic: the grid cost to the goal (Dijkstra from it, 8-connected),
  // up to a bound past the start; cells beyond get the bound.
  const std::size_t n = costs.size();
  std::vector<float> to_goal(n, std::numeric_limits<float>::infinity());
  {
    std::vector<uint8_t> done(n, 0);
    std::priority_queue<std::pair<float, int32_t>, std::vector<std::pair<float, int32_t>>, std::greater<>> q;
    to_goal[g_cell] = 0.0f;
    q.push({0.0f, g_cell});
    float bound = std::numeric_limits<float>::infinity();
    while (!q.empty()) {
      const auto [d, i] = q.top();
      q.pop();
      if (done[i]) continue;
      if (d > bound) break;
      done[i] = 1;
      if (i == s_cell) bound = 2.0f * d + 4.0f;
      const int x = i % w, y = i / w;
      for (int k = 0; k < 8; ++k) {
        static const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
        static const int dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
        const int nx = x + dx[k], ny = y + dy[k];
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const int32_t j = ny * w + nx;
        const double f = cellFactor(j);
        if (done[j] || f < 0.0) continue;
        const float c = d + static_cast<float>((k < 4 ? res : res * M_SQRT2) * f);
        if (c < to_goal[j]) {
          to_goal[j] = c;
          q.push({c, j});
        }
      }
    }
    if (!done[s_cell]) return fail("no path: goal unreachable");
    for (std::size_t i = 0; i < n; ++i) {
      if (!done[i] && to_goal[i] < std::numeric_limits<float>::infinity()) to_goal[i] = bound;
    }
  }

  // A* over (cell, heading).
  std::vector<Node> nodes;
  nodes.reserve(1 << 16);
  std::unordered_map<uint32_t, int32_t> index;
  index.reserve(1 << 16);
  auto nodeOf = [&](uint32_t state) {
    auto it = index.find(state);
    if (it != index.end()) return it->second;
    const int32_t id = static_cast<int32_t>(nodes.size());
    nodes.push_back({state, std::numeric_limits<float>::infinity(), -1, 0, false});
    index.emplace(state, id);
    return id;
  };
  auto centre = [&](int32_t cell, double& x, double& y) { costmap.cellToWorld(cell % w, cell / w, x, y); };
  auto fits = [&](int32_t id) {
    Node& nd = nodes[id];
    if (!(nd.flags & kFitChecked)) {
      double x, y;
      centre(static_cast<int32_t>(nd.state / kHeadings), x, y);
      nd.flags |= kFitChecked;
      if (!costmap.footprintInCollision({x, y, headingOf(nd.state % kHeadings)})) nd.flags |= kFits;
    }
    return (nd.flags & kFits) != 0;
  };
  // Turning from heading k to k + 1 at the node's cell.
  auto turnUpFree = [&](int32_t id) {
    Node& nd = nodes[id];
    if (!(nd.flags & kTurnChecked)) {
      double x, y;
      const int k = static_cast<int>(nd.state % kHeadings);
      centre(static_cast<int32_t>(nd.state / kHeadings), x, y);
      nd.flags |= kTurnChecked;
      if (turnFree(costmap, x, y, headingOf(k), headingOf((k + 1) % kHeadings))) nd.flags |= kTurnFree;
    }
    return (nd.flags & kTurnFree) != 0;
  };
  std::priority_queue<Open, std::vector<Open>, Later> open;
  auto push = [&](int32_t id, double g, int32_t parent) {
    Node& nd = nodes[id];
    if (nd.closed || !(g < nd.g)) return;
    nd.g = static_cast<float>(g);
    nd.parent = parent;
    open.push({static_cast<float>(g + o.heuristic_weight * to_goal[nd.state / kHeadings]), nd.g, id});
  };
  // Start: every heading the chair can turn to where it stands, and where it
  // cannot turn (in a doorway, say), those it can turn to after driving
  // straight ahead some way first. Such a seed's parent is -2 - its entry in `ahead`.
  std::vector<Pose2D> ahead;
  auto seed = [&](const Pose2D& at, int32_t cell, double cost, int32_t parent) {
    for (int k = 0; k < kHeadings; ++k) {
      if (!turnFree(costmap, at.x, at.y, at.theta, headingOf(k))) continue;
      const int32_t id = nodeOf(static_cast<uint32_t>(cell) * kHeadings + k);
      nodes[id].flags |= kFitChecked | kFits;
      push(id, cost + o.rotation_cost_m * std::fabs(wheelchair_hw::normalizeAngle(headingOf(k) - at.theta)), parent);
    }
  };
  seed(start, s_cell, 0.0, -1);
  for (int step = 1; open.empty() && step <= static_cast<int>(std::ceil(o.max_straight_start_m / res)); ++step) {
    const Pose2D at{start.x + step * res * std::cos(start.theta), start.y + step * res * std::sin(start.theta), start.theta};
    int cx = 0, cy = 0;
    if (!costmap.worldToCell(at.x, at.y, cx, cy) || costmap.footprintInCollision(at)) break;
    ahead.push_back(at);
    seed(at, static_cast<int32_t>(costmap.index(cx, cy)), step * res, -1 - static_cast<int32_t>(ahead.size()));
  }
  if (open.empty()) return fail("start is in collision (the chair cannot turn where it stands, nor ahead)");

  int32_t reached = -1;
  double gcx = 0, gcy = 0;
  centre(g_cell, gcx, gcy);
  while (!open.empty()) {
    const Open top = open.top();
    open.pop();
    if (nodes[top.node].closed) continue;
    nodes[top.node].closed = true;
    ++r.expanded;
    if ((r.expanded & 255) == 0 && now() - t0 > o.time_limit_s) {
      r.timed_out = true;
      return fail("no path found within " + std::to_string(o.time_limit_s) + " s");
    }
    const uint32_t state = nodes[top.node].state;
    const int32_t cell = static_cast<int32_t>(state / kHeadings);
    const int k = static_cast<int>(state % kHeadings);
    const double g = nodes[top.node].g;
    if (cell == g_cell && turnFree(costmap, gcx, gcy, headingOf(k), goal.theta)) {
      reached = top.node;
      break;
    }
    // Forward along the heading.
    const int x = cell % w + kDx[k], y = cell / w + kDy[k];
    if (x >= 0 && y >= 0 && x < w && y < h) {
      const int32_t next_cell = y * w + x;
      const double f = cellFactor(next_cell);
      if (f >= 0.0) {
        const int32_t id = nodeOf(static_cast<uint32_t>(next_cell) * kHeadings + k);
        if (!nodes[id].closed && fits(id)) push(id, g + res * std::hypot(kDx[k], kDy[k]) * f, top.node);
      }
    }
    // Turns on the spot, one heading either way.
    const int up = (k + 1) % kHeadings, down = (k + kHeadings - 1) % kHeadings;
    const double up_cost = o.rotation_cost_m * std::fabs(wheelchair_hw::normalizeAngle(headingOf(up) - headingOf(k)));
    const double down_cost = o.rotation_cost_m * std::fabs(wheelchair_hw::normalizeAngle(headingOf(k) - headingOf(down)));
    if (turnUpFree(top.node)) {
      const int32_t id = nodeOf(static_cast<uint32_t>(cell) * kHeadings + up);
      nodes[id].flags |= kFitChecked | kFits;
      push(id, g + up_cost, top.node);
    }
    const int32_t down_id = nodeOf(static_cast<uint32_t>(cell) * kHeadings + down);
    if (!nodes[down_id].closed && turnUpFree(down_id)) {
      nodes[down_id].flags |= kFitChecked | kFits;
      push(down_id, g + down_cost, top.node);
    }
  }
  if (reached < 0) return fail("no path: no way for the footprint to the goal");

  // The lattice path as positions, each with the headings the chair takes there in turn.
  struct Stop {
    double x, y;
    std::vector<double> headings;  // arrival first, departure last
    uint8_t cost;                  // of the centre cell
  };
  std::vector<int32_t> chain;
  for (int32_t id = reached; id >= 0; id = nodes[id].parent) chain.push_back(id);
  std::reverse(chain.begin(), chain.end());
  std::vector<Stop> stops;
  const int32_t first_parent = nodes[chain.front()].parent;
  if (first_parent <= -2) {
    // Straight ahead from the start first, to where the chair can turn.
    const Pose2D& at = ahead[static_cast<std::size_t>(-2 - first_parent)];
    int cx = 0, cy = 0;
    costmap.worldToCell(at.x, at.y, cx, cy);
    stops.push_back({start.x, start.y, {start.theta}, costs[s_cell]});
    stops.push_back({at.x, at.y, {start.theta}, costs[costmap.index(cx, cy)]});
  }
  for (int32_t id : chain) {
    const int32_t cell = static_cast<int32_t>(nodes[id].state / kHeadings);
    const double th = headingOf(static_cast<int>(nodes[id].state % kHeadings));
    double x, y;
    centre(cell, x, y);
    if (stops.empty() || stops.back().x != x || stops.back().y != y) {
      stops.push_back({x, y, {th}, costs[cell]});
    } else {
      stops.back().headings.push_back(th);
    }
  }
  if (first_parent > -2) {
    stops.front().x = start.x;
    stops.front().y = start.y;
    stops.front().headings.insert(stops.front().headings.begin(), start.theta);
  }
  stops.back().x = goal.x;
  stops.back().y = goal.y;
  stops.back().headings.push_back(goal.theta);

  // A straight segment from a to b facing along it: centre cells no costlier
  // than `budget` and the footprint clear (a translation along the heading
  // sweeps no more than its two ends when shorter than the footprint).
  auto segmentFree = [&](double ax, double ay, double bx, double by, uint8_t budget) {
    const double len = std::hypot(bx - ax, by - ay);
    if (len < 1e-9) return true;
    const double th = std::atan2(by - ay, bx - ax);
    const double u0 = (ax - costmap.originX()) / res, v0 = (ay - costmap.originY()) / res;
    const double u1 = (bx - costmap.originX()) / res, v1 = (by - costmap.originY()) / res;
    const bool blocked = detail::traverseSegment(u0, v0, u1, v1, [&](int i, int j) {
      if (i < 0 || j < 0 || i >= w || j >= h) return true;
      const int32_t c = j * w + i;
      return cellFactor(c) < 0.0 || (costs[c] != Costmap::kUnknown && costs[c] > budget);
    });
    if (blocked) return false;
    const int steps = std::max(1, static_cast<int>(std::ceil(len / 0.25)));
    for (int s = 1; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      if (costmap.footprintInCollision({ax + t * (bx - ax), ay + t * (by - ay), th})) return false;
    }
    return true;
  };

  // Merge the lattice runs into straight segments where they fit, keeping the
  // lattice's own moves (and turns) where no straight segment does.
  std::vector<Pose2D>& path = r.path;
  auto turnAt = [&](double x, double y, double from, double to, bool always) {
    const double turn = std::fabs(wheelchair_hw::normalizeAngle(to - from));
    if (turn < 1e-9 || (!always && turn <= o.spot_turn_rad)) return;
    if (path.empty() || path.back().x != x || path.back().y != y || path.back().theta != from) path.push_back({x, y, from});
    path.push_back({x, y, to});
  };
  auto driveTo = [&](double ax, double ay, double bx, double by) {
    const double th = std::atan2(by - ay, bx - ax);
    const double len = std::hypot(bx - ax, by - ay);
    const int steps = std::max(1, static_cast<int>(std::ceil(len / o.waypoint_spacing_m)));
    if (path.empty() || path.back().x != ax || path.back().y != ay) path.push_back({ax, ay, th});
    else path.back().theta = th;
    for (int s = 1; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      path.push_back({ax + t * (bx - ax), ay + t * (by - ay), th});
    }
    r.length_m += len;
  };
  double heading = start.theta;
  std::size_t i = 0;
  const std::size_t last = stops.size() - 1;
  while (i < last) {
    const Stop& a = stops[i];
    std::size_t best = 0;
    double best_th = 0.0;
    uint8_t budget = a.cost;
    for (std::size_t j = i + 1; j <= last; ++j) {
      const Stop& b = stops[j];
      budget = std::max(budget, b.cost);
      if (std::hypot(b.x - a.x, b.y - a.y) > o.max_segment_m) break;
      const double th = std::atan2(b.y - a.y, b.x - a.x);
      // Then the lattice's heading on arrival at b (at the goal: the goal's).
      const double leave = j == last ? goal.theta : b.headings.front();
      if (turnFree(costmap, a.x, a.y, heading, th) && segmentFree(a.x, a.y, b.x, b.y, budget) &&
          turnFree(costmap, b.x, b.y, th, leave)) {
        best = j;
        best_th = th;
      } else if (best > 0) {
        break;
      }
    }
    if (best > 0) {
      turnAt(a.x, a.y, heading, best_th, false);
      driveTo(a.x, a.y, stops[best].x, stops[best].y);
      heading = best_th;
      i = best;
      continue;
    }
    // The lattice's own turns here, then its move to the next position.
    for (double th : a.headings) {
      turnAt(a.x, a.y, heading, th, true);
      heading = th;
    }
    driveTo(a.x, a.y, stops[i + 1].x, stops[i + 1].y);
    heading = std::atan2(stops[i + 1].y - a.y, stops[i + 1].x - a.x);
    ++i;
  }
  if (path.empty()) path.push_back(start);
  path.push_back(goal);  // the controller turns to its heading there
  r.ok = true;
  r.time_s = now() - t0;
  return r;
}

}  // namespace wheelchair_nav
