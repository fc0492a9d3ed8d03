#include "wheelchair_sim/simulation_setup.h"

#include <cmath>
#include <stdexcept>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/sensor_config.h"
#include "wheelchair_sim/odometry_noise.h"
#include "wheelchair_sim/world_loader.h"

namespace wheelchair_sim {

using wheelchair_hw::ConfigError;

SimulationSetup::SimulationSetup(const Options& options) : options_(options) {
  const std::string& p = options_.key_prefix;
  if (!(options_.tick > 0.0 && options_.tick <= 1.0)) throw ConfigError("", p + "tick", "must be in (0, 1] s");

  model_ = options_.model.empty() ? wheelchair_hw::WheelchairModel() : wheelchair_hw::WheelchairModel::load(options_.model);
  if (!options_.mounts.empty()) {
    sensors_ = options_.mounts;
  } else {
    sensors_ = options_.sensors.empty() ? wheelchair_hw::SensorConfig::defaults(model_)
                                        : wheelchair_hw::SensorConfig::load(options_.sensors, model_);
  }

  std::unique_ptr<OdometryNoise> noise;
  try {
    noise = OdometryNoise::create(options_.noise);
  } catch (const std::invalid_argument& e) {
    throw ConfigError("", p + "noise", e.what());
  }

  if (options_.world.empty()) throw ConfigError("", p + "world", "no world given");
  try {
    world_file_ = WorldLoader::resolve(options_.world);
  } catch (const ConfigError& e) {
    // The loader names the option as a command line does; say it the adapter's way.
    const std::string head = (e.file().empty() ? std::string("<input>") : e.file()) + ": " + e.key() + ": ";
    const std::string what = e.what();
    if (e.key() != "--world" || p == "--" || what.compare(0, head.size(), head) != 0) throw;
    throw ConfigError(e.file(), p + "world", what.substr(head.size()));
  }
  world_ = WorldLoader::load(world_file_);

  if (!options_.circuit.empty()) circuit_ = Circuit::load(options_.circuit, model_);

  if (options_.has_start) {
    const wheelchair_hw::Pose2D& s = options_.start;
    if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.theta)) {
      throw ConfigError("", p + "start", "must be three finite numbers [x, y, yaw]");
    }
    start_ = {s.x, s.y, wheelchair_hw::normalizeAngle(s.theta)};
    start_source_ = "option";
  } else if (circuit_ && circuit_->start(start_)) {
    start_source_ = "circuit";
  } else if (world_->defaultStart(start_)) {
    start_source_ = "world";
  } else {
    throw ConfigError(world_file_, "start",
                      "the world states no start pose" + std::string(circuit_ ? " and neither does the circuit" : "") +
                          "; give " + p + "start");
  }

  Simulation::Options sim;
  sim.tick = options_.tick;
  sim.seed = options_.seed;
  sim.start = start_;
  simulation_ = std::make_unique<Simulation>(world_, model_, sensors_, std::move(noise), sim);
}

}  // namespace wheelchair_sim
