#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/scan.h"
#include "wheelchair_hw/sensor_mount.h"
#include "wheelchair_hw/velocity_command.h"
#include "wheelchair_hw/wheelchair_model.h"
#include "wheelchair_sim/diff_drive.h"
#include "wheelchair_sim/footprint_checker.h"
#include "wheelchair_sim/odometry_noise.h"
#include "wheelchair_sim/random.h"
#include "wheelchair_sim/ray_caster.h"
#include "wheelchair_sim/world.h"

namespace wheelchair_sim {

// The whole simulated chair in lockstep: the caller calls step() with a
// command and reads back ground truth, odometry and any scans that became due.
// No threads, no clocks: as fast as the CPU allows, bit-identical for a seed.
class Simulation {
 public:
  struct Options {
    double tick = 0.01;    // s; ground truth and odometry at 100 Hz
    uint64_t seed = 1;
    wheelchair_hw::Pose2D start;
  };

  // Throws wheelchair_hw::ConfigError if the chair at the start pose is in
  // collision or a sensor sits inside an obstacle, naming the sensor.
  Simulation(std::shared_ptr<const World> world, const wheelchair_hw::WheelchairModel& model,
             std::vector<wheelchair_hw::SensorMount> sensors, std::unique_ptr<OdometryNoise> noise,
             const Options& options);

  // Advances one tick; the command is clamped to the chair's limits.
  void step(const wheelchair_hw::VelocityCommand& command);

  double time() const { return static_cast<double>(ticks_) * options_.tick; }
  uint64_t ticks() const { return ticks_; }
  // True pose in the world (map) frame.
  const wheelchair_hw::Pose2D& groundTruth() const { return truth_; }
  // Odometry pose in the odom frame (which starts at the start pose).
  const wheelchair_hw::Pose2D& odometry() const { return odometry_; }
  // True body velocity and the velocity the odometry reports.
  const wheelchair_hw::VelocityCommand& velocity() const { return velocity_; }
  const wheelchair_hw::VelocityCommand& odometryVelocity() const { return odometry_velocity_; }
  // Scans completed during the last step, in sensor order then time; their
  // buffers are reused by the next step.
  const std::vector<wheelchair_hw::Scan>& scans() const { return due_; }
  // Contacts with obstacles so far (touches less than 0.5 s apart count once),
  // and whether the last tick was blocked.
  int collisions() const { return collisions_; }
  bool inContact() const { return in_contact_; }
  uint64_t scansProduced() const { return scans_produced_; }

  const std::vector<wheelchair_hw::SensorMount>& sensors() const { return sensors_; }
  const World& world() const { return *world_; }
  const wheelchair_hw::WheelchairModel& model() const { return drive_.model(); }
  const Options& options() const { return options_; }

  // Casts one scan of sensor i from a chair pose (no noise, no timing).
  void castScan(std::size_t i, const wheelchair_hw::Pose2D& chair_pose, bool with_noise,
                wheelchair_hw::Scan& out);

 private:
  struct Sensor {
    const ObstacleGrid* slice;
    RayCaster caster;
    Random random;
    std::vector<double> cos_beam, sin_beam;  // beam directions in the chair frame
    std::vector<double> dir_x, dir_y, range;  // per-scan scratch: world directions, ranges
    uint64_t scans_done = 0;
  };

  std::shared_ptr<const World> world_;
  DiffDrive drive_;
  std::vector<wheelchair_hw::SensorMount> sensors_;
  std::unique_ptr<OdometryNoise> noise_;
  Options options_;
  FootprintChecker footprint_;
  std::vector<Sensor> state_;
  std::vector<wheelchair_hw::Scan> due_;
  Random odometry_random_;
  uint64_t ticks_ = 0;
  wheelchair_hw::Pose2D truth_;
  wheelchair_hw::Pose2D odometry_;
  wheelchair_hw::VelocityCommand velocity_;
  wheelchair_hw::VelocityCommand odometry_velocity_;
  int collisions_ = 0;
  bool in_contact_ = false;
  double last_contact_ = -1e9;
  uint64_t scans_produced_ = 0;
};

}  // namespace wheelchair_sim
