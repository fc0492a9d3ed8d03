#pragma once

#include "wheelchair_sim/circuit.h"
#include "wheelchair_sim/line_follower.h"

namespace wheelchair_sim {

// Drives a waypoint polyline (`loops` times round when `closed`) with the
// line follower. The dissertation's back-and-forth circuit is the polyline
// from -> to -> from, repeated.
class WaypointCircuit : public Circuit {
 public:
  WaypointCircuit(std::string name, std::vector<wheelchair_hw::Point2D> waypoints, int loops, bool closed,
                  const LineFollower::Options& options, double time_limit);
  // The dissertation's circuit in the small room: from (-6, 0) to (6, 0) and back.
  static std::unique_ptr<WaypointCircuit> backAndForth(const wheelchair_hw::Point2D& from,
                                                       const wheelchair_hw::Point2D& to, int laps,
                                                       const LineFollower::Options& options);

  std::string name() const override { return name_; }
  bool start(wheelchair_hw::Pose2D& pose) const override;
  wheelchair_hw::VelocityCommand command(double time, const wheelchair_hw::Pose2D& pose) override;
  bool finished() const override { return follower_.finished(); }
  double timeLimit() const override { return time_limit_; }

 private:
  std::string name_;
  wheelchair_hw::Pose2D start_;
  LineFollower follower_;
  double time_limit_;
};

}  // namespace wheelchair_sim
