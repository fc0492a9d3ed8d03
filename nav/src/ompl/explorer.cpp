#include "wheelchair_nav/explorer.h"
#include "wheelchair_nav/drivable_path.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace wheelchair_nav {

using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;

namespace {

GridPlanner::Options reachOptions() {
  GridPlanner::Options o;
  o.algorithm = GridPlanner::Algorithm::kDijkstra;
  o.cost_weight = 0.0;  // lengths
  o.lethal_cost = Costmap::kInscribed;
  o.allow_unknown = false;
  return o;
}

}  // namespace

Explorer::Explorer(Options options)
    : options_(options), search_(options_.frontiers), reach_(reachOptions()), blacklist_(options_.blacklist),
      view_(options_.view) {
  const Options& o = options_;
  if (!(o.progress_timeout_s > 0.0)) throw std::invalid_argument("Explorer: progress_timeout_s must be > 0");
  if (!(o.progress_distance_m > 0.0)) throw std::invalid_argument("Explorer: progress_distance_m must be > 0");
  if (!(o.reselect_interval_s > 0.0)) throw std::invalid_argument("Explorer: reselect_interval_s must be > 0");
  if (!(o.same_goal_m >= 0.0)) throw std::invalid_argument("Explorer: same_goal_m must be >= 0");
  if (!(o.time_limit_s >= 0.0)) throw std::invalid_argument("Explorer: time_limit_s must be >= 0");
  if (!(o.max_backoff_m >= 0.0)) throw std::invalid_argument("Explorer: max_backoff_m must be >= 0");
  if (!(o.switch_margin >= 0.0)) throw std::invalid_argument("Explorer: switch_margin must be >= 0");
  if (o.blacklist_retries < 0) throw std::invalid_argument("Explorer: blacklist_retries must be >= 0");
  if (!(o.view_gain_scale >= 0.0) || !std::isfinite(o.view_gain_scale)) {
    throw std::invalid_argument("Explorer: view_gain_scale must be finite and >= 0");
  }
}

std::vector<double> Explorer::reachFrom(const Costmap& costmap, const Pose2D& robot) const {
  int rx = 0, ry = 0;
  if (!costmap.worldToCell(robot.x, robot.y, rx, ry)) return {};
  Point2D start{robot.x, robot.y};
  if (costmap.cost(rx, ry) >= Costmap::kInscribed) {
    const int r = static_cast<int>(std::ceil(costmap.circumscribedRadius() / costmap.resolution()));
    int best = Costmap::kInscribed;
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (dx * dx + dy * dy > r * r) continue;
        const uint8_t c = costmap.cost(rx + dx, ry + dy);
        if (c < best) {
          best = c;
          costmap.cellToWorld(rx + dx, ry + dy, start.x, start.y);
        }
      }
    }
  }
  return reach_.costsFrom(costmap, start);
}

bool Explorer::goalFor(const FrontierSearch::Frontier& f, const Costmap& costmap, const Pose2D& robot,
                       Pose2D& goal, const std::vector<double>* reach, double* distance) const {
  // Candidates: the frontier cells nearest its centroid, then the one nearest the robot.
  std::vector<Point2D> candidates = f.points;
  std::sort(candidates.begin(), candidates.end(), [&](const Point2D& a, const Point2D& b) {
    return std::hypot(a.x - f.centroid.x, a.y - f.centroid.y) < std::hypot(b.x - f.centroid.x, b.y - f.centroid.y);
  });
  if (candidates.size() > 8) candidates.resize(8);
  candidates.push_back(f.nearest);
  // Two passes: first only poses where the chair can turn on the spot (the
  // centre a circumscribed radius from any obstacle), so that it is never
  // sent into a corner it cannot leave; then any pose the footprint fits.
  const double step = costmap.resolution() * 2.0;
  const double turn_clearance = costmap.circumscribedRadius() + costmap.resolution();
  for (int pass = 0; pass < 2; ++pass) {
  for (const Point2D& c : candidates) {
    double ux = c.x - robot.x, uy = c.y - robot.y;
    const double n = std::hypot(ux, uy);
    if (n < 1e-6) {
      ux = std::cos(robot.theta);
      uy = std::sin(robot.theta);
    } else {
      ux /= n;
      uy /= n;
    }
    const double heading = std::atan2(uy, ux);
    for (double back = 0.0; back <= options_.max_backoff_m + 1e-9; back += step) {
      const Pose2D p{c.x - ux * back, c.y - uy * back, heading};
      const uint8_t cost = costmap.costAt(p.x, p.y);
      if (cost == Costmap::kUnknown || cost >= Costmap::kInscribed) continue;
      int cx = 0, cy = 0;
      if (!costmap.worldToCell(p.x, p.y, cx, cy)) continue;
      if (pass == 0 && costmap.obstacleDistance(cx, cy) < turn_clearance) continue;
      double way = 0.0;
      if (reach) {
        way = (*reach)[costmap.index(cx, cy)];
        if (!std::isfinite(way)) continue;
      }
      // Where it cannot turn freely, the chair must still be able to turn into the goal's heading.
      if (!costmap.footprintInCollision(p) && (pass == 0 || DrivablePath::turnsInto(costmap, p))) {
        goal = p;
        if (distance) *distance = way;
        return true;
      }
    }
  }
  }
  return false;
}

double Explorer::goalCost(const FrontierSearch::Frontier& f, double way) const {
  return search_.cost(way, f.size_m);
}

Explorer::Choice Explorer::bestByGoalPath(const std::vector<FrontierSearch::Frontier>& frontiers,
                                          const Costmap& costmap, const Pose2D& robot,
                                          const std::vector<double>& reach) const {
  // The way to a goal is at least the straight line to its frontier less the
  // backoff: frontiers in the order of that bound, until it beats the best.
  std::vector<std::pair<double, const FrontierSearch::Frontier*>> order;
  order.reserve(frontiers.size());
  for (const FrontierSearch::Frontier& f : frontiers) {
    const double shortest = std::max(0.0, f.min_distance - options_.max_backoff_m);
    order.emplace_back(search_.cost(shortest, f.size_m), &f);
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  Choice best;
  for (const auto& entry : order) {
    if (best.frontier && entry.first >= best.cost) break;
    Pose2D goal;
    double way = 0.0;
    if (!goalFor(*entry.second, costmap, robot, goal, &reach, &way)) continue;
    const double cost = goalCost(*entry.second, way);
    if (!best.frontier || cost < best.cost) best = {entry.second, goal, cost};
  }
  return best;
}

Explorer::Choice Explorer::bestByView(const std::vector<FrontierSearch::Frontier>& frontiers,
                                      const wheelchair_hw::OccupancyGrid& map, const Costmap& costmap,
                                      const Pose2D& robot, const std::vector<double>* reach) const {
  Choice best;
  for (const FrontierSearch::Frontier& f : frontiers) {
    Pose2D goal;
    if (!goalFor(f, costmap, robot, goal, reach)) continue;
    const double cost = f.cost - options_.view_gain_scale * view_.unknownArea(map, goal);
    if (!best.frontier || cost < best.cost) best = {&f, goal, cost};
  }
  return best;
}

void Explorer::dropGoal(const std::string& why) {
  if (has_goal_) blacklist_.add(target_);
  has_goal_ = false;
  last_drop_ = why;
  last_select_ = -1e300;  // choose again now
}

Explorer::Decision Explorer::update(const wheelchair_hw::OccupancyGrid& map, const Costmap& costmap, const Pose2D& pose,
                                    double now, Navigator::State navigator) {
  Decision d;
  if (!started_) {
    started_ = true;
    start_time_ = now;
    last_progress_ = now;
  }
  if (done_) {
    d.kind = Decision::Kind::kDone;
    d.reason = last_drop_;
    return d;
  }
  if (options_.time_limit_s > 0.0 && now - start_time_ >= options_.time_limit_s) {
    done_ = true;
    last_drop_ = "time limit reached";
    d.kind = Decision::Kind::kDone;
    d.reason = last_drop_;
    return d;
  }
  if (has_goal_) {
    if (navigator == Navigator::State::kAborted) {
      dropGoal("the navigator aborted the goal");
    } else if (navigator == Navigator::State::kSucceeded) {
      // Arrived: a frontier still there (out of the sensors' sight from the
      // goal) would only bring the chair back to the same spot.
      dropGoal("");
    } else {
      const double dist = std::hypot(goal_.x - pose.x, goal_.y - pose.y);
      if (dist < best_distance_ - options_.progress_distance_m) {
        best_distance_ = dist;
        last_progress_ = now;
      } else if (now - last_progress_ > options_.progress_timeout_s) {
        dropGoal("no progress towards the goal for " + std::to_string(static_cast<int>(options_.progress_timeout_s)) + " s");
      }
    }
  }
  if (now - last_select_ < options_.reselect_interval_s) {
    d.reason = last_drop_;
    return d;
  }
  last_select_ = now;
  int rx = 0, ry = 0;
  if (!map.cellOf(pose.x, pose.y, rx, ry)) {
    d.reason = "the chair is not on the map yet";
    return d;
  }
  const std::vector<FrontierSearch::Frontier> all = search_.search(map, pose);
  const std::vector<FrontierSearch::Frontier> frontiers = blacklist_.filter(all);
  d.frontiers = frontiers.size();
  // The goal's frontier as it is now; another must beat it by switch_margin.
  auto isCurrent = [&](const FrontierSearch::Frontier& f) {
    return std::hypot(f.centroid.x - target_.x, f.centroid.y - target_.y) <= options_.same_goal_m;
  };
  bool current_seen = false;
  double current_cost = 0.0;
  if (has_goal_) {
    for (const FrontierSearch::Frontier& f : frontiers) {
      if (isCurrent(f)) {
        current_seen = true;
        current_cost = f.cost;
        break;
      }
    }
  }
  d.reason = last_drop_;
  const std::vector<double> reach = options_.reachable_goals ? reachFrom(costmap, pose) : std::vector<double>();
  const std::vector<double>* reach_ptr = reach.empty() ? nullptr : &reach;
  auto setGoal = [&](const FrontierSearch::Frontier& f, const Pose2D& goal) {
    has_goal_ = true;
    target_ = f.centroid;
    goal_ = goal;
    best_distance_ = std::hypot(goal.x - pose.x, goal.y - pose.y);
    last_progress_ = now;
    d.kind = Decision::Kind::kNewGoal;
    d.goal = goal;
    return d;
  };
  if (reach_ptr && options_.goal_path_distance) {
    const Choice best = bestByGoalPath(frontiers, costmap, pose, reach);
    if (best.frontier) {
      if (has_goal_ && current_seen) {
        // The current frontier's cost the same way (if it still has a reachable goal).
        for (const FrontierSearch::Frontier& f : frontiers) {
          if (!isCurrent(f)) continue;
          Pose2D goal;
          double way = 0.0;
          if (goalFor(f, costmap, pose, goal, reach_ptr, &way)) {
            const double cost = goalCost(f, way);
            if (isCurrent(*best.frontier) || best.cost > cost - options_.switch_margin) return d;
          }
          break;
        }
      }
      return setGoal(*best.frontier, best.goal);
    }
  } else if (options_.view_gain_scale > 0.0) {
    // Committed: the goal stays while its frontier is there (a view's gain
    // shrinks as the chair nears it, and re-choosing would swing between views).
    if (has_goal_ && current_seen) return d;
    const Choice best = bestByView(frontiers, map, costmap, pose, reach_ptr);
    if (best.frontier) return setGoal(*best.frontier, best.goal);
  } else {
    for (const FrontierSearch::Frontier& f : frontiers) {
      if (has_goal_ && current_seen && (isCurrent(f) || f.cost > current_cost - options_.switch_margin)) return d;
      Pose2D goal;
      if (!goalFor(f, costmap, pose, goal, reach_ptr)) continue;
      return setGoal(f, goal);
    }
  }
  if (has_goal_) return d;  // none better reachable: keep going
  if (!all.empty() && !blacklist_.empty() && retries_ < options_.blacklist_retries) {
    // The map has grown since those goals failed: try them again.
    ++retries_;
    last_drop_ = "every frontier left was blacklisted: cleared the blacklist (" + std::to_string(retries_) + " of " +
                 std::to_string(options_.blacklist_retries) + ")";
    blacklist_.clear();
    last_select_ = -1e300;
    d.reason = last_drop_;
    return d;
  }
  done_ = true;
  if (all.empty()) {
    last_drop_ = "no frontier left";
  } else {
    // Which frontiers were left (the largest three), for whoever wonders why.
    std::string left;
    for (std::size_t k = 0; k < all.size() && k < 3; ++k) {
      char text[96];
      std::snprintf(text, sizeof text, "%s%.2f m at (%.2f, %.2f)", k ? ", " : "", all[k].size_m, all[k].centroid.x,
                    all[k].centroid.y);
      left += text;
    }
    if (all.size() > 3) left += ", ...";
    last_drop_ = "no frontier with a reachable goal left (" + std::to_string(all.size()) + ": " + left + ")";
  }
  d.kind = Decision::Kind::kDone;
  d.reason = last_drop_;
  return d;
}

}  // namespace wheelchair_nav
