#include "wheelchair_sim/sim_driver_backend.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_sim/sim_base_driver.h"
#include "wheelchair_sim/sim_lidar_driver.h"

namespace wheelchair_sim {

using wheelchair_hw::ConfigError;

namespace {

class Parameters {
 public:
  explicit Parameters(const wheelchair_hw::DriverBackend::Settings& s) : s_(s) {
    static const std::set<std::string> kKnown{"world", "noise", "seed", "x", "y", "yaw", "tick", "range_noise"};
    for (const auto& kv : s_.parameters) {
      if (!kKnown.count(kv.first)) fail(kv.first, "unknown parameter (world, noise, seed, x, y, yaw, tick, range_noise)");
    }
  }
  bool has(const std::string& key) const { return s_.parameters.count(key) > 0; }
  std::string text(const std::string& key, const std::string& fallback) const {
    auto it = s_.parameters.find(key);
    return it == s_.parameters.end() ? fallback : it->second;
  }
  double number(const std::string& key, double fallback) const {
    if (!has(key)) return fallback;
    const std::string t = text(key, "");
    char* end = nullptr;
    errno = 0;
    const double d = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || errno != 0 || !std::isfinite(d)) fail(key, "expected a finite number, got '" + t + "'");
    return d;
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ConfigError(s_.parameter_source, s_.parameter_prefix + key, what);
  }

 private:
  const wheelchair_hw::DriverBackend::Settings& s_;
};

}  // namespace

void SimDriverBackend::configure(const Settings& settings) {
  const Parameters p(settings);
  LiveSimulation::Options o;
  SimulationSetup::Options& s = o.setup;
  s.key_prefix = settings.parameter_prefix;
  s.world = p.text("world", s.world);
  s.noise = p.text("noise", s.noise);
  const double seed = p.number("seed", 1.0);
  if (seed < 0.0 || seed != std::floor(seed) || seed > 9.0e15) p.fail("seed", "must be a whole number >= 0");
  s.seed = static_cast<uint64_t>(seed);
  s.has_start = p.has("x") || p.has("y") || p.has("yaw");
  s.start = {p.number("x", 0.0), p.number("y", 0.0), p.number("yaw", 0.0)};
  s.tick = p.number("tick", s.tick);
  const double range_noise = p.number("range_noise", 0.03);
  if (range_noise < 0.0) p.fail("range_noise", "must be >= 0");
  s.model = settings.model;
  if (settings.mounts.empty()) {
    // The base alone: a sensor the simulation needs but nobody reads.
    wheelchair_hw::SensorMount none;
    none.name = "unused_laser";
    s.mounts.push_back(none);
  }
  for (wheelchair_hw::SensorMount m : settings.mounts) {
    m.noise_std = range_noise;
    s.mounts.push_back(m);
  }
  if (!(settings.ticks_per_revolution > 0.0)) p.fail("ticks_per_rev", "must be > 0");
  o.ticks_per_revolution = settings.ticks_per_revolution;
  o.clock = settings.clock;
  simulation_ = std::make_shared<LiveSimulation>(o);
}

std::unique_ptr<wheelchair_hw::LidarDriver> SimDriverBackend::makeLidar(std::size_t index) {
  if (!simulation_) throw std::logic_error("SimDriverBackend: makeLidar before configure");
  return std::make_unique<SimLidarDriver>(simulation_, index);
}

std::unique_ptr<wheelchair_hw::BaseDriver> SimDriverBackend::makeBase() {
  if (!simulation_) throw std::logic_error("SimDriverBackend: makeBase before configure");
  return std::make_unique<SimBaseDriver>(simulation_);
}

}  // namespace wheelchair_sim
