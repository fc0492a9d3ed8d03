#include "wheelchair_sim/waypoint_circuit.h"

#include <cmath>
#include <stdexcept>

namespace wheelchair_sim {

using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;

namespace {
// The full path: a closed polygon is driven round `loops` times back to its
// first point; an open polyline is driven there and back alternately.
std::vector<Point2D> expand(const std::vector<Point2D>& waypoints, int loops, bool closed) {
  if (waypoints.size() < 2) throw std::invalid_argument("a circuit needs at least two waypoints");
  if (loops < 1) throw std::invalid_argument("loops must be at least 1");
  std::vector<Point2D> out = {waypoints.front()};
  const std::size_t n = waypoints.size();
  for (int l = 0; l < loops; ++l) {
    if (closed) {
      for (std::size_t k = 1; k <= n; ++k) out.push_back(waypoints[k % n]);
    } else {
      const bool forward = l % 2 == 0;
      for (std::size_t k = 1; k < n; ++k) out.push_back(forward ? waypoints[k] : waypoints[n - 1 - k]);
    }
  }
  return out;
}

double pathLength(const std::vector<Point2D>& p) {
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) total += std::hypot(p[i + 1].x - p[i].x, p[i + 1].y - p[i].y);
  return total;
}
}  // namespace

WaypointCircuit::WaypointCircuit(std::string name, std::vector<Point2D> waypoints, int loops, bool closed,
                                 const LineFollower::Options& options, double time_limit)
    : name_(std::move(name)),
      follower_(expand(waypoints, loops, closed), options),
      time_limit_(time_limit) {
  const std::vector<Point2D> path = expand(waypoints, loops, closed);
  start_ = {path[0].x, path[0].y, std::atan2(path[1].y - path[0].y, path[1].x - path[0].x)};
  if (!(time_limit_ > 0.0)) {
    // Generous: three times the driving time plus every turn at the turn rate, plus a minute.
    const double turns = static_cast<double>(path.size()) * M_PI / options.turn_rate;
    time_limit_ = 3.0 * pathLength(path) / options.speed + turns + 60.0;
  }
}

std::unique_ptr<WaypointCircuit> WaypointCircuit::backAndForth(const Point2D& from, const Point2D& to, int laps,
                                                               const LineFollower::Options& options) {
  // There and back is one lap: the open line from -> to driven 2 * laps times.
  return std::make_unique<WaypointCircuit>("back_and_forth", std::vector<Point2D>{from, to}, 2 * laps, false,
                                           options, 0.0);
}

bool WaypointCircuit::start(Pose2D& pose) const {
  pose = start_;
  return true;
}

wheelchair_hw::VelocityCommand WaypointCircuit::command(double, const Pose2D& pose) {
  return follower_.command(pose);
}

}  // namespace wheelchair_sim
