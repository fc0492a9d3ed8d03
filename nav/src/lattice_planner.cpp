#include "wheelchair_nav/lattice_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "grid_traversal.h"
#include "wheelchair_nav/drivable_path.h"

namespace wheelchair_nav {

using wheelchair_hw::Pose2D;

namespace {

constexpr int kHeadings = 32;
// The lattice directions in cells, counter-clockwise from +x: the primitive
// vectors with components up to 3 (steps of 7 to 18 degrees). A move goes
// from cell centre to cell centre.
struct Directions {
  int dx[kHeadings], dy[kHeadings];
  double heading[kHeadings];
  Directions() {
    const int quadrant[8][2] = {{1, 0}, {3, 1}, {2, 1}, {3, 2}, {1, 1}, {2, 3}, {1, 2}, {1, 3}};
    for (int q = 0; q < 4; ++q) {
      for (int i = 0; i < 8; ++i) {
        int x = quadrant[i][0], y = quadrant[i][1];
        for (int r = 0; r < q; ++r) {
          const int t = x;
          x = -y;
          y = t;
        }
        dx[8 * q + i] = x;
        dy[8 * q + i] = y;
        heading[8 * q + i] = std::atan2(y, x);
      }
    }
  }
};
const Directions kDirections;

double headingOf(int k) { return kDirections.heading[k]; }

// A start that the costmap shows touching an obstacle may move this far
// straight ahead or back unchecked, as OmplPlanner's start_escape_m does.
constexpr double kStartTolerance_m = 0.1;
// A search that runs out of states having reached less than this area (the
// chair's centre, m2) was boxed in at its start.
constexpr double kBoxedInArea_m2 = 2.0;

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
  if (o.max_expansions < 0) fail("max_expansions must be >= 0");
  if (!(o.clearance_m >= 0.0) || !std::isfinite(o.clearance_m)) fail("clearance_m must be finite and >= 0");
  if (!(o.heuristic_weight >= 1.0) || !std::isfinite(o.heuristic_weight)) fail("heuristic_weight must be finite and >= 1");
  if (!(o.max_segment_m > 0.0)) fail("max_segment_m must be > 0");
  if (!(o.max_straight_start_m >= 0.0)) fail("max_straight_start_m must be >= 0");
  if (!(o.reverse_cost_factor >= 1.0) || !std::isfinite(o.reverse_cost_factor)) {
    fail("reverse_cost_factor must be finite and >= 1");
  }
  if (!(o.spot_turn_rad >= 0.0)) fail("spot_turn_rad must be >= 0");
  if (!(o.waypoint_spacing_m > 0.0)) fail("waypoint_spacing_m must be > 0");
}

struct LatticePlanner::Prepared {
  double factor[256];  // step factor per cost value; negative where the chair's centre may not be
  int32_t s_cell = 0, g_cell = 0;
  double gcx = 0.0, gcy = 0.0;  // the goal cell's centre
  std::vector<float> to_goal;  // the heuristic
  // A search ends in the goal's cell, facing heading k, when the chair can
  // turn from there to the goal's heading.
  bool endsIn(const Costmap& costmap, int k, double goal_theta, double turn_margin) const {
    return DrivablePath::turnFree(costmap, gcx, gcy, headingOf(k), goal_theta, turn_margin);
  }
  double cellFactor(const std::vector<uint8_t>& costs, int32_t i) const {
    return i == s_cell ? std::max(1.0, factor[costs[i]]) : factor[costs[i]];
  }
};

LatticePlanner::Result LatticePlanner::plan(const Costmap& costmap, const Pose2D& start, const Pose2D& goal) const {
  const double t0 = now();
  const Options& o = options_;
  Result r;
  auto fail = [&](const std::string& why) {
    r.ok = false;
    r.reason = why;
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
  Prepared p;
  p.s_cell = static_cast<int32_t>(costmap.index(sx, sy));
  p.g_cell = static_cast<int32_t>(costmap.index(gx, gy));
  costmap.cellToWorld(gx, gy, p.gcx, p.gcy);
  for (int c = 0; c < 256; ++c) {
    if (c == Costmap::kUnknown) {
      p.factor[c] = o.allow_unknown ? 1.0 + o.cost_weight * o.unknown_cost / 252.0 : -1.0;
    } else {
      p.factor[c] = c >= Costmap::kInscribed ? -1.0 : 1.0 + o.cost_weight * c / 252.0;
    }
  }
  const int32_t g_cell = p.g_cell, s_cell = p.s_cell;
  if (p.factor[costs[g_cell]] < 0.0) {
    return fail(costs[g_cell] == Costmap::kUnknown ? "goal is in unknown space" : "goal is too close to obstacles");
  }

  // The heuristic: the grid cost to the goal (Dijkstra from it, 8-connected),
  // up to a bound past the start; cells beyond get the bound.
  const std::size_t n = costs.size();
  std::vector<float>& to_goal = p.to_goal;
  to_goal.assign(n, std::numeric_limits<float>::infinity());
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
        const double f = p.cellFactor(costs, j);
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

  // With the clearance all along first; where that finds nothing, at the
  // turns only (a controller holds a straight line better than the point of
  // a turn); then without. The checks and the heuristic above serve all three.
  const double c = o.clearance_m;
  // turn, move, share of the time and of the expansions (all three passes together)
  const double passes[3][3] = {{c, c, 0.4}, {c, 0.0, 0.7}, {0.0, 0.0, 1.0}};
  // A search can only end in a heading the chair fits in at the goal's cell
  // and ends in (Prepared::endsIn) with the pass's margins. Without one the
  // search would only use up its budget (a goal in a tight room, say), so
  // that pass is skipped.
  auto canFinish = [&](double turn_margin, double move_margin) {
    for (int k = 0; k < kHeadings; ++k) {
      if (DrivablePath::clear(costmap, {p.gcx, p.gcy, headingOf(k)}, move_margin) &&
          p.endsIn(costmap, k, goal.theta, turn_margin)) {
        return true;
      }
    }
    return false;
  };
  int expanded = 0;
  for (const auto& pass : passes) {
    if (c <= 0.0 && pass[2] < 1.0) continue;
    if (!canFinish(pass[0], pass[1])) {
      r = fail("no path: at the goal the chair cannot turn to its heading");
      r.expanded = expanded;
      continue;
    }
    const int budget = o.max_expansions > 0
                           ? std::max(1, static_cast<int>(std::lround(pass[2] * o.max_expansions)) - expanded)
                           : 0;
    r = search(costmap, start, goal, p, pass[0], pass[1], t0, t0 + pass[2] * o.time_limit_s, budget);
    r.expanded += expanded;
    if (r.ok || r.expanded == expanded) return r;  // found, or failed before searching
    expanded = r.expanded;
  }
  return r;
}

LatticePlanner::Result LatticePlanner::search(const Costmap& costmap, const Pose2D& start, const Pose2D& goal,
                                              const Prepared& p, double turn_margin, double move_margin, double t0,
                                              double deadline, int max_expanded) const {
  const Options& o = options_;
  Result r;
  auto fail = [&](const std::string& why) {
    r.ok = false;
    r.reason = why;
    r.path.clear();
    r.time_s = now() - t0;
    return r;
  };
  const int w = costmap.width(), h = costmap.height();
  const double res = costmap.resolution();
  const std::vector<uint8_t>& costs = costmap.costs();
  const int32_t s_cell = p.s_cell, g_cell = p.g_cell;
  const std::vector<float>& to_goal = p.to_goal;
  auto cellFactor = [&](int32_t i) { return p.cellFactor(costs, i); };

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
      if (DrivablePath::clear(costmap, {x, y, headingOf(nd.state % kHeadings)}, move_margin)) nd.flags |= kFits;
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
      if (DrivablePath::turnFree(costmap, x, y, headingOf(k), headingOf((k + 1) % kHeadings), turn_margin)) {
        nd.flags |= kTurnFree;
      }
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
  // straight ahead (or back) some way first. Such a seed's parent is -2 - its
  // entry in `ahead`.
  std::vector<Pose2D> ahead;
  auto seed = [&](const Pose2D& at, int32_t cell, double cost, int32_t parent) {
    for (int k = 0; k < kHeadings; ++k) {
      if (!DrivablePath::turnFree(costmap, at.x, at.y, at.theta, headingOf(k))) continue;
      const int32_t id = nodeOf(static_cast<uint32_t>(cell) * kHeadings + k);
      nodes[id].flags |= kFitChecked | kFits;
      push(id, cost + o.rotation_cost_m * std::fabs(wheelchair_hw::normalizeAngle(headingOf(k) - at.theta)), parent);
    }
  };
  seed(start, s_cell, 0.0, -1);
  const int straight_steps = static_cast<int>(std::ceil(o.max_straight_start_m / res));
  for (int sense : {1, -1}) {
    if (!open.empty() || (sense < 0 && !o.allow_reverse)) break;
    for (int step = 1; open.empty() && step <= straight_steps; ++step) {
      const double d = sense * step * res;
      const Pose2D at{start.x + d * std::cos(start.theta), start.y + d * std::sin(start.theta), start.theta};
      int cx = 0, cy = 0;
      if (!costmap.worldToCell(at.x, at.y, cx, cy)) break;
      // The first few centimetres may still touch what the start pose touches.
      if (step * res > kStartTolerance_m && costmap.footprintInCollision(at)) break;
      ahead.push_back(at);
      const double cost = step * res * (sense > 0 ? 1.0 : o.reverse_cost_factor);
      seed(at, static_cast<int32_t>(costmap.index(cx, cy)), cost, -1 - static_cast<int32_t>(ahead.size()));
    }
  }
  if (open.empty()) {
    r.boxed_in = true;
    return fail("start is in collision (the chair cannot turn where it stands, nor ahead or back)");
  }

  int32_t reached = -1;
  while (!open.empty()) {
    const Open top = open.top();
    open.pop();
    if (nodes[top.node].closed) continue;
    nodes[top.node].closed = true;
    ++r.expanded;
    if (max_expanded > 0 && r.expanded > max_expanded) {
      r.timed_out = true;
      return fail("no path found within " + std::to_string(o.max_expansions) + " expansions");
    }
    if ((r.expanded & 255) == 0 && now() > deadline) {
      r.timed_out = true;
      return fail("no path found within " + std::to_string(o.time_limit_s) + " s");
    }
    const uint32_t state = nodes[top.node].state;
    const int32_t cell = static_cast<int32_t>(state / kHeadings);
    const int k = static_cast<int>(state % kHeadings);
    const double g = nodes[top.node].g;
    if (cell == g_cell && p.endsIn(costmap, k, goal.theta, turn_margin)) {
      reached = top.node;
      break;
    }
    // Forward along the heading, and back.
    const int dx = kDirections.dx[k], dy = kDirections.dy[k];
    for (int sense : {1, -1}) {
      if (sense < 0 && !o.allow_reverse) break;
      const int x = cell % w + sense * dx, y = cell / w + sense * dy;
      if (x < 0 || y < 0 || x >= w || y >= h) continue;
      const int32_t next_cell = y * w + x;
      const double f = cellFactor(next_cell);
      if (f < 0.0) continue;
      const int32_t id = nodeOf(static_cast<uint32_t>(next_cell) * kHeadings + k);
      const double step = res * std::hypot(dx, dy) * f * (sense > 0 ? 1.0 : o.reverse_cost_factor);
      if (!nodes[id].closed && fits(id)) push(id, g + step, top.node);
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
  if (reached < 0) {
    // Every state reachable from the start was expanded: when they cover
    // only a few cells, the trouble is where the chair stands, not the goal.
    std::vector<int32_t> cells;
    for (const Node& nd : nodes) {
      if (nd.closed) cells.push_back(static_cast<int32_t>(nd.state / kHeadings));
    }
    std::sort(cells.begin(), cells.end());
    const double area = static_cast<double>(std::unique(cells.begin(), cells.end()) - cells.begin()) * res * res;
    char text[160];
    if (area < kBoxedInArea_m2) {
      r.boxed_in = true;
      std::snprintf(text, sizeof text, "no path: the chair is boxed in (it can get to only %.2g m2 from where it stands)",
                    area);
    } else {
      std::snprintf(text, sizeof text, "no path: no way for the footprint to the goal (%.1f m2 searched)", area);
    }
    return fail(text);
  }

  // The lattice path as positions, each with the headings the chair takes
  // there in turn, and whether it backs into it.
  struct Stop {
    double x, y;
    std::vector<double> headings;  // arrival first, departure last
    uint8_t cost;                  // of the centre cell
    bool reverse;                  // the move here is backwards
  };
  auto backwards = [](double ax, double ay, double bx, double by, double heading) {
    return (bx - ax) * std::cos(heading) + (by - ay) * std::sin(heading) < 0.0;
  };
  std::vector<int32_t> chain;
  for (int32_t id = reached; id >= 0; id = nodes[id].parent) chain.push_back(id);
  std::reverse(chain.begin(), chain.end());
  std::vector<Stop> stops;
  const int32_t first_parent = nodes[chain.front()].parent;
  if (first_parent <= -2) {
    // Straight ahead (or back) from the start first, to where the chair can turn.
    const Pose2D& at = ahead[static_cast<std::size_t>(-2 - first_parent)];
    int cx = 0, cy = 0;
    costmap.worldToCell(at.x, at.y, cx, cy);
    stops.push_back({start.x, start.y, {start.theta}, costs[s_cell], false});
    stops.push_back({at.x, at.y, {start.theta}, costs[costmap.index(cx, cy)],
                     backwards(start.x, start.y, at.x, at.y, start.theta)});
  }
  for (int32_t id : chain) {
    const int32_t cell = static_cast<int32_t>(nodes[id].state / kHeadings);
    const double th = headingOf(static_cast<int>(nodes[id].state % kHeadings));
    double x, y;
    centre(cell, x, y);
    if (stops.empty() || stops.back().x != x || stops.back().y != y) {
      const bool back = !stops.empty() && backwards(stops.back().x, stops.back().y, x, y, th);
      stops.push_back({x, y, {th}, costs[cell], back});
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

  // A straight segment from a to b facing along it (or backing along it):
  // centre cells no costlier than `budget`, and the footprint clear.
  auto segmentFree = [&](double ax, double ay, double bx, double by, uint8_t budget, bool reverse) {
    const double u0 = (ax - costmap.originX()) / res, v0 = (ay - costmap.originY()) / res;
    const double u1 = (bx - costmap.originX()) / res, v1 = (by - costmap.originY()) / res;
    const bool blocked = detail::traverseSegment(u0, v0, u1, v1, [&](int i, int j) {
      if (i < 0 || j < 0 || i >= w || j >= h) return true;
      const int32_t c = j * w + i;
      return cellFactor(c) < 0.0 || (costs[c] != Costmap::kUnknown && costs[c] > budget);
    });
    return !blocked && DrivablePath::straightFree(costmap, ax, ay, bx, by, reverse, move_margin);
  };

  // Merge the lattice runs into straight segments where they fit, keeping the
  // lattice's own moves (and turns) where no straight segment does.
  DrivablePath path(o.waypoint_spacing_m, o.spot_turn_rad);
  path.start(start);
  std::size_t i = 0;
  const std::size_t last = stops.size() - 1;
  while (i < last) {
    const Stop& a = stops[i];
    std::size_t best = 0;
    double best_th = 0.0;
    uint8_t budget = a.cost;
    // Runs merge while the lattice moves the same way (forwards or backwards).
    const bool reverse = stops[i + 1].reverse;
    for (std::size_t j = i + 1; j <= last && stops[j].reverse == reverse; ++j) {
      const Stop& b = stops[j];
      budget = std::max(budget, b.cost);
      if (std::hypot(b.x - a.x, b.y - a.y) > o.max_segment_m) break;
      const double th = reverse ? std::atan2(a.y - b.y, a.x - b.x) : std::atan2(b.y - a.y, b.x - a.x);
      // Then the lattice's heading on arrival at b (at the goal: the goal's).
      const double leave = j == last ? goal.theta : b.headings.front();
      if (DrivablePath::turnFree(costmap, a.x, a.y, path.heading(), th, turn_margin) &&
          segmentFree(a.x, a.y, b.x, b.y, budget, reverse) &&
          DrivablePath::turnFree(costmap, b.x, b.y, th, leave, turn_margin)) {
        best = j;
        best_th = th;
      } else if (best > 0) {
        break;
      }
    }
    if (best > 0) {
      path.turnTo(best_th, false);
      path.moveTo(stops[best].x, stops[best].y, reverse);
      i = best;
      continue;
    }
    // The lattice's own turns here, then its move to the next position.
    for (double th : a.headings) path.turnTo(th, true);
    path.moveTo(stops[i + 1].x, stops[i + 1].y, reverse);
    ++i;
  }
  path.finish(goal);  // the controller turns to its heading there
  r.path = std::move(path.poses());
  r.length_m = path.length();
  r.ok = true;
  r.time_s = now() - t0;
  return r;
}

}  // namespace wheelchair_nav
