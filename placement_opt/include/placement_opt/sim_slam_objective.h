#pragma once

#include <memory>
#include <string>
#include <vector>

#include "placement_opt/placement_state.h"
#include "placement_opt/score.h"
#include "placement_opt/state_space.h"
#include "slam_plugins/placement_objective.h"
#include "slam_plugins/slam_config.h"
#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_hw/sensor_mount.h"
#include "wheelchair_hw/stamped_pose.h"
#include "wheelchair_hw/wheelchair_model.h"
#include "wheelchair_sim/world.h"

namespace placement_opt {

// The objective of the placement optimiser, all in one process and in
// lockstep: for each repeat and each (world, circuit) pair, the simulator
// drives the chair round the circuit with the candidate's LiDARs, every scan
// goes to a fresh SLAM backend, and the SLAM's poses are scored against the
// ground truth (eq. 4.11 by default). Repeat k uses seed `seed + k` for the
// simulator's noise and the SLAM, for every candidate alike (common random
// numbers), so that two candidates differ only by their placement. The
// value is the mean over repeats (and pairs), with a 95% interval.
// Thread-safe: evaluate() may run on several threads at once.
class SimSlamObjective {
 public:
  struct Options {
    std::vector<std::string> worlds = {"small_room"};
    std::vector<std::string> circuits = {"back_and_forth"};  // one per world, or one for all
    slam_plugins::SlamConfig slam;       // plugin and its settings
    slam_plugins::PlacementObjective::Options metric;
    std::string trajectory = "online";   // scored: "online" (the dissertation's) or "revised"
    int repeats = 1;
    uint64_t seed = 1;
    std::string noise = "thesis";
    wheelchair_hw::SensorMount sensor;   // what the genes do not set: rate, noise, min range
    wheelchair_hw::WheelchairModel model;
  };

  // Loads the worlds and checks the circuits; throws wheelchair_hw::ConfigError.
  explicit SimSlamObjective(const Options& options);

  // One drive of the first world with the first repeat's seed, kept for
  // pictures: the SLAM's map and poses (in its map frame, which starts at the
  // start pose) and the ground truth in that frame.
  struct Recording {
    wheelchair_hw::OccupancyGrid map;
    std::vector<wheelchair_hw::StampedPose> slam, truth;
    wheelchair_hw::Pose2D start;  // the start pose in the world
  };

  Score evaluate(const StateSpace& space, const PlacementState& state) const;
  // Throws what the drive throws (wheelchair_hw::ConfigError, std::runtime_error).
  Recording record(const std::vector<wheelchair_hw::SensorMount>& mounts) const;
  Score evaluateMounts(const std::vector<wheelchair_hw::SensorMount>& mounts) const;
  // Everything that changes a score, as JSON: what the store's key hashes.
  std::string configJson() const;
  const Options& options() const { return options_; }

 private:
  Options options_;
  std::vector<std::shared_ptr<const wheelchair_sim::World>> worlds_;
  std::vector<std::string> circuits_;
};

}  // namespace placement_opt
