#include "wheelchair_nav/drivable_path.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wheelchair_nav {

using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;

DrivablePath::DrivablePath(double waypoint_spacing_m, double spot_turn_rad)
    : spacing_(waypoint_spacing_m), spot_turn_rad_(spot_turn_rad) {
  if (!(spacing_ > 0.0)) throw std::invalid_argument("DrivablePath: waypoint spacing must be > 0");
  if (!(spot_turn_rad_ >= 0.0)) throw std::invalid_argument("DrivablePath: spot_turn_rad must be >= 0");
}

void DrivablePath::start(const Pose2D& pose) {
  poses_.assign(1, pose);
  heading_ = pose.theta;
  length_ = 0.0;
}

void DrivablePath::turnTo(double heading, bool always) {
  const double turn = std::fabs(wheelchair_hw::normalizeAngle(heading - heading_));
  if (turn < 1e-9 || poses_.empty()) {
    heading_ = heading;
    return;
  }
  if (!always && turn <= spot_turn_rad_) {
    poses_.back().theta = heading;  // left to the controller
  } else {
    const Pose2D& last = poses_.back();
    poses_.push_back({last.x, last.y, heading});
  }
  heading_ = heading;
}

void DrivablePath::moveTo(double x, double y, bool reverse) {
  const Pose2D from = poses_.back();
  const double len = std::hypot(x - from.x, y - from.y);
  if (len < 1e-9) return;
  const double th = reverse ? std::atan2(from.y - y, from.x - x) : std::atan2(y - from.y, x - from.x);
  poses_.back().theta = th;
  const int steps = std::max(1, static_cast<int>(std::ceil(len / spacing_)));
  for (int s = 1; s <= steps; ++s) {
    const double t = static_cast<double>(s) / steps;
    poses_.push_back({from.x + t * (x - from.x), from.y + t * (y - from.y), th});
  }
  heading_ = th;
  length_ += len;
}

void DrivablePath::finish(const Pose2D& goal) {
  driveTo(goal.x, goal.y);
  const Pose2D& last = poses_.back();
  if (last.theta != goal.theta || poses_.size() == 1) poses_.push_back(goal);
  heading_ = goal.theta;
}

double DrivablePath::length(const std::vector<Pose2D>& path) {
  double sum = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) sum += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  return sum;
}

double DrivablePath::driveTime(const std::vector<Pose2D>& path, std::size_t from, const Pose2D& pose, double speed,
                               double turn_rate) {
  if (from >= path.size()) return 0.0;
  double metres = std::hypot(path[from].x - pose.x, path[from].y - pose.y);
  double radians = std::fabs(wheelchair_hw::normalizeAngle(path[from].theta - pose.theta));
  for (std::size_t i = from + 1; i < path.size(); ++i) {
    metres += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    radians += std::fabs(wheelchair_hw::normalizeAngle(path[i].theta - path[i - 1].theta));
  }
  return metres / speed + radians / turn_rate;
}

bool DrivablePath::clear(const Costmap& costmap, const Pose2D& pose, double margin, bool whole) {
  if (whole ? costmap.wholeFootprintInCollision(pose) : costmap.footprintInCollision(pose)) return false;
  if (margin <= 0.0) return true;
  const double res = costmap.resolution();
  // Between cell centres: the lethal cell's centre is half a cell inside the obstacle.
  const double need = margin + 0.5 * res;
  int cx = 0, cy = 0;
  if (costmap.worldToCell(pose.x, pose.y, cx, cy) && costmap.obstacleDistance(cx, cy) >= costmap.circumscribedRadius() + need) {
    return true;
  }
  // The outline, a cell apart.
  const std::vector<Point2D>& v = whole ? costmap.options().footprint.vertices() : costmap.footprint().vertices();
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Point2D& a = v[i];
    const Point2D& b = v[(i + 1) % v.size()];
    const int steps = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / res)));
    for (int k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      const double bx = a.x + t * (b.x - a.x), by = a.y + t * (b.y - a.y);
      if (!costmap.worldToCell(pose.x + c * bx - s * by, pose.y + s * bx + c * by, cx, cy)) return false;
      if (costmap.obstacleDistance(cx, cy) < need) return false;
    }
  }
  return true;
}

bool DrivablePath::turnFree(const Costmap& costmap, double x, double y, double from, double to, double margin) {
  const double turn = wheelchair_hw::normalizeAngle(to - from);
  if (std::fabs(turn) < 1e-12) return true;
  const int steps = std::max(1, static_cast<int>(std::ceil(std::fabs(turn) / (3.0 * M_PI / 180.0))));
  for (int s = 1; s <= steps; ++s) {
    if (!clear(costmap, {x, y, from + turn * s / steps}, margin, true)) return false;
  }
  return true;
}

bool DrivablePath::turnsInto(const Costmap& costmap, const Pose2D& pose, int headings) {
  for (int k = 0; k < headings; ++k) {
    const double from = 2.0 * M_PI * k / headings;
    if (clear(costmap, {pose.x, pose.y, from}) && turnFree(costmap, pose.x, pose.y, from, pose.theta)) return true;
  }
  return false;
}

bool DrivablePath::straightFree(const Costmap& costmap, double ax, double ay, double bx, double by, bool reverse,
                                double margin) {
  const double len = std::hypot(bx - ax, by - ay);
  if (len < 1e-9) return true;
  const double th = reverse ? std::atan2(ay - by, ax - bx) : std::atan2(by - ay, bx - ax);
  const int steps = std::max(1, static_cast<int>(std::ceil(len / 0.25)));
  for (int s = 0; s <= steps; ++s) {
    const double t = static_cast<double>(s) / steps;
    if (!clear(costmap, {ax + t * (bx - ax), ay + t * (by - ay), th}, margin)) return false;
  }
  return true;
}

bool DrivablePath::throughVertices(const Costmap& costmap, const Pose2D& start, const std::vector<Point2D>& vertices,
                                   const Pose2D& goal, double waypoint_spacing_m, double spot_turn_rad,
                                   std::vector<Pose2D>& path) {
  DrivablePath b(waypoint_spacing_m, spot_turn_rad);
  b.start(start);
  std::vector<Point2D> points = vertices;
  points.push_back({goal.x, goal.y});
  for (const Point2D& v : points) {
    const Pose2D& at = b.poses().back();
    if (std::hypot(v.x - at.x, v.y - at.y) < 1e-9) continue;
    const double th = std::atan2(v.y - at.y, v.x - at.x);
    if (!turnFree(costmap, at.x, at.y, b.heading(), th) || !straightFree(costmap, at.x, at.y, v.x, v.y)) return false;
    b.turnTo(th, false);
    b.driveTo(v.x, v.y);
  }
  if (!turnFree(costmap, goal.x, goal.y, b.heading(), goal.theta)) return false;
  b.finish(goal);
  path = std::move(b.poses());
  return true;
}

}  // namespace wheelchair_nav
