#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/sensor_mount.h"
#include "wheelchair_hw/wheelchair_model.h"
#include "wheelchair_sim/circuit.h"
#include "wheelchair_sim/simulation.h"
#include "wheelchair_sim/world.h"

namespace wheelchair_sim {

// Everything a simulated run is made of, loaded from names and files and
// validated before anything runs: the chair model, the sensors, the world,
// an optional circuit, the start pose and the Simulation itself. Shared by
// the run_circuit tool and the Sim nodelet, which only differ in where the
// options come from (command line, ROS parameters).
class SimulationSetup {
 public:
  struct Options {
    std::string world = "small_room";  // world name or file (WorldLoader)
    std::string sensors;               // sensor YAML; empty: SensorConfig::defaults
    std::vector<wheelchair_hw::SensorMount> mounts;  // non-empty: these instead of `sensors`
    std::string model;                 // chair model YAML; empty: the default chair
    std::string circuit;               // circuit name or YAML; empty: none (driven from outside)
    std::string noise = "thesis";      // thesis | probabilistic | none
    uint64_t seed = 1;
    // An explicit start pose wins; else the circuit's start; else the world's.
    bool has_start = false;
    wheelchair_hw::Pose2D start;
    double tick = 0.01;  // s
    // How the adapter spells option names in errors: "--" (command line) or "~" (ROS parameters).
    std::string key_prefix = "--";
  };

  // Throws wheelchair_hw::ConfigError naming the file (or option) and key.
  explicit SimulationSetup(const Options& options);

  const Options& options() const { return options_; }
  const wheelchair_hw::WheelchairModel& model() const { return model_; }
  const std::vector<wheelchair_hw::SensorMount>& sensors() const { return sensors_; }
  const std::shared_ptr<const World>& world() const { return world_; }
  // The file the world was loaded from.
  const std::string& worldFile() const { return world_file_; }
  // Null when no circuit was asked for.
  Circuit* circuit() { return circuit_.get(); }
  const wheelchair_hw::Pose2D& start() const { return start_; }
  // Where the start pose came from: "option", "circuit" or "world".
  const std::string& startSource() const { return start_source_; }
  Simulation& simulation() { return *simulation_; }
  const Simulation& simulation() const { return *simulation_; }

 private:
  Options options_;
  wheelchair_hw::WheelchairModel model_;
  std::vector<wheelchair_hw::SensorMount> sensors_;
  std::shared_ptr<const World> world_;
  std::string world_file_;
  std::unique_ptr<Circuit> circuit_;
  wheelchair_hw::Pose2D start_;
  std::string start_source_;
  std::unique_ptr<Simulation> simulation_;
};

}  // namespace wheelchair_sim
