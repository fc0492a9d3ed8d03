#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <vector>

#include "wheelchair_hw/scan.h"
#include "wheelchair_hw/sensor_mount.h"
#include "wheelchair_hw/velocity_command.h"
#include "wheelchair_hw/wheel_state.h"
#include "wheelchair_sim/diff_drive.h"
#include "wheelchair_sim/simulation_setup.h"

namespace wheelchair_sim {

// The lockstep Simulation paced by a clock, for drivers that run in real
// time (the Hw nodelet's `sim` backend): whoever asks for data first runs the
// simulation up to the clock's now. Thread-safe; scans are queued per sensor
// and wheel encoders are counted from the odometry's wheel velocities, so a
// base driver reads ticks as it would from the real chair's CAN bus.
class LiveSimulation {
 public:
  struct Options {
    SimulationSetup::Options setup;
    double ticks_per_revolution = 4096.0;
    std::function<double()> clock;  // seconds; default the steady clock
    std::size_t queue_length = 4;   // scans kept per sensor; older ones are dropped
    double max_catch_up_s = 5.0;    // further behind than this (a stalled process): skip ahead
  };

  // Throws wheelchair_hw::ConfigError as SimulationSetup does.
  explicit LiveSimulation(const Options& options);

  std::size_t sensorCount() const { return setup_.sensors().size(); }
  const wheelchair_hw::SensorMount& mount(std::size_t i) const { return setup_.sensors().at(i); }
  const wheelchair_hw::WheelchairModel& model() const { return setup_.model(); }

  // The next scan of sensor i (stamped on the clock); false after timeout_s.
  bool nextScan(std::size_t i, wheelchair_hw::Scan& scan, double timeout_s);
  // The encoder state of a tick not read before; false after timeout_s.
  bool nextWheelState(wheelchair_hw::WheelState& state, double timeout_s);
  // Held until the next command; clamped to the chair's limits by the simulation.
  void command(const wheelchair_hw::VelocityCommand& command);
  wheelchair_hw::Pose2D groundTruth();
  uint64_t scansDropped();

 private:
  double now() const;
  void advance();  // with mutex_ held
  wheelchair_hw::WheelState wheelState() const;
  // Polls `ready` (with mutex_ held) after advancing, a tick apart, until timeout_s.
  bool waitFor(const std::function<bool()>& ready, double timeout_s);

  Options options_;
  SimulationSetup setup_;
  DiffDrive drive_;  // the wheel velocities of the odometry
  std::mutex mutex_;
  double start_ = 0.0;  // clock time at simulation time 0
  wheelchair_hw::VelocityCommand command_;
  std::vector<std::deque<wheelchair_hw::Scan>> queues_;
  double left_angle_ = 0.0, right_angle_ = 0.0;  // wheel angles (rad)
  double left_rate_ = 0.0, right_rate_ = 0.0;    // rad/s
  uint64_t wheel_ticks_read_ = 0;  // simulation tick of the last state read
  uint64_t dropped_ = 0;
};

}  // namespace wheelchair_sim
