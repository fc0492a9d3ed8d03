#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "slam_plugins/slam_config.h"
#include "slam_plugins/slam_backend.h"
#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_hw/sensor_mount.h"
#include "wheelchair_hw/stamped_pose.h"
#include "wheelchair_nav/explorer.h"
#include "wheelchair_nav/navigator.h"

namespace wheelchair_nav {

// Frontier exploration of a simulated world in lockstep, in one process and
// as fast as the CPU allows: the simulator's scans and odometry feed a SLAM
// backend; its map and pose feed the costmap (with the live scans), the
// explorer and the navigator, whose commands drive the simulated chair.
// Everything runs in the SLAM map frame, which starts at the start pose.
class ExplorationRun {
 public:
  struct Options {
    std::string world = "small_room";  // name or file (wheelchair_sim::WorldLoader)
    std::string sensors;                // sensor YAML; "" the default front LiDAR
    double max_range_m = 0.0;           // > 0: every sensor's and SLAM's max range
    std::string noise = "thesis";
    uint64_t seed = 1;
    slam_plugins::SlamConfig slam;      // backend and its settings
    double time_limit_s = 1200.0;       // simulated
    double control_period_s = 0.1;
    double map_period_s = 2.0;          // SLAM map -> costmap
    double coverage_period_s = 10.0;    // coverage samples
    Navigator::Options navigator;
    Explorer::Options explorer;
    Costmap::Options costmap;
    std::function<void(double, const std::string&)> log;  // events (goals, aborts), when set
    Options();
  };

  struct CoverageSample {
    double t = 0.0;      // simulated s
    double share = 0.0;  // of the reachable free area, mapped free
  };

  struct Command {
    double t = 0.0;  // simulated s: holds from here until the next
    wheelchair_hw::VelocityCommand command;
  };

  struct Result {
    std::string world_file;
    wheelchair_hw::Pose2D start;                     // in the world: the SLAM map frame's origin
    std::vector<wheelchair_hw::SensorMount> sensors;  // as simulated
    std::string finish;  // "no frontier left", "time limit", ...
    double sim_s = 0.0;
    double wall_s = 0.0;
    double coverage = 0.0;           // at the end
    double time_to_95_s = -1.0;      // first sample >= 95%; -1: never
    std::vector<CoverageSample> coverage_curve;
    int goals = 0, goals_reached = 0, goals_aborted = 0, collisions = 0;
    double stuck_s = 0.0;  // stuckSeconds() of the true path
    // The reachable free area (ReachableArea: where the chair's footprint can go
    // from the start), and all free cells 8-connected to the start, for comparison.
    std::size_t reachable_cells = 0;
    double reachable_m2 = 0.0;
    double connected_free_m2 = 0.0;
    double coverage_of_connected = 0.0;  // at the end, of the connected free cells
    wheelchair_hw::OccupancyGrid world;  // the world's reference map
    std::vector<uint8_t> reachable;      // per world cell: in the reachable free area
    wheelchair_hw::OccupancyGrid map;  // SLAM's, at the end
    std::vector<wheelchair_hw::StampedPose> slam_online, truth, odometry;  // in the SLAM map frame
    std::vector<wheelchair_hw::StampedPose> slam_revised;  // the backend's trajectory at the end
    std::vector<Command> commands;  // the drive, to replay it (wheelchair_sim's cmd_vel_replay)
    slam_plugins::CostSummary slam_cost;
  };

  explicit ExplorationRun(Options options) : options_(std::move(options)) {}
  // Throws wheelchair_hw::ConfigError (world, sensors, SLAM settings).
  Result run() const;

  // Per world cell, with `map`'s frame at `map_in_world` in the world.
  enum CellCoverage : uint8_t { kUnreachable = 0, kMissed = 1, kMapped = 2 };
  static std::vector<uint8_t> coverageCells(const wheelchair_hw::OccupancyGrid& world,
                                            const std::vector<uint8_t>& reachable,
                                            const wheelchair_hw::OccupancyGrid& map,
                                            const wheelchair_hw::Pose2D& map_in_world);
  // Time in spells of at least min_s during which the chair stayed within
  // radius_m of where the spell began (s): a chair stuck at a door, say.
  static double stuckSeconds(const std::vector<wheelchair_hw::StampedPose>& path, double radius_m = 0.5,
                             double min_s = 60.0);
  // Share of the `reachable` cells that `map` (whose frame sits at `map_in_world`) shows as known free.
  static double coverage(const wheelchair_hw::OccupancyGrid& world, const std::vector<uint8_t>& reachable,
                         std::size_t reachable_count, const wheelchair_hw::OccupancyGrid& map,
                         const wheelchair_hw::Pose2D& map_in_world);

 private:
  Options options_;
};

}  // namespace wheelchair_nav
