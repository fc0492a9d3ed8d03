#include "placement_opt/sim_slam_objective.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "slam_plugins/backend_registry.h"
#include "slam_plugins/trajectory.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/json_object.h"
#include "wheelchair_sim/circuit.h"
#include "wheelchair_sim/circuit_runner.h"
#include "wheelchair_sim/odometry_noise.h"
#include "wheelchair_sim/simulation.h"
#include "wheelchair_sim/world_loader.h"

namespace placement_opt {

using wheelchair_hw::ConfigError;
using wheelchair_hw::JsonObject;
using wheelchair_hw::SensorMount;
using wheelchair_hw::StampedPose;

namespace {
// Two-sided 97.5% quantile of Student's t for n - 1 degrees of freedom.
double tQuantile(int n) {
  static const double kTable[] = {0.0, 12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262,
                                  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093};
  const int dof = n - 1;
  if (dof < 1) return 0.0;
  if (dof < 20) return kTable[dof];
  return dof < 30 ? 2.06 : (dof < 60 ? 2.02 : 1.96);
}

// Runs one drive: the simulator feeds the SLAM; returns the scored trajectory.
struct Drive : wheelchair_sim::CircuitRunner::Listener {
  slam_plugins::SlamBackend* slam = nullptr;
  std::vector<StampedPose> truth, online;
  double last_time = 0.0;
  wheelchair_hw::Pose2D last_odometry;
  void onScan(const wheelchair_sim::Simulation& sim, const wheelchair_hw::Scan& scan) override {
    // The odometry at the scan's stamp, between the last tick's and this one's.
    const double span = sim.time() - last_time;
    const double f = span > 0.0 ? std::min(1.0, std::max(0.0, (scan.stamp - last_time) / span)) : 1.0;
    const wheelchair_hw::Pose2D step = last_odometry.between(sim.odometry());
    const wheelchair_hw::Pose2D odometry =
        last_odometry * wheelchair_hw::Pose2D(f * step.x, f * step.y, f * step.theta);
    slam->addScan(scan, odometry);
    online.push_back({scan.stamp, slam->pose()});
  }
  void onTick(const wheelchair_sim::Simulation& sim, const wheelchair_hw::VelocityCommand&) override {
    truth.push_back({sim.time(), sim.groundTruth()});
    last_time = sim.time();
    last_odometry = sim.odometry();
  }
};
}  // namespace

SimSlamObjective::SimSlamObjective(const Options& options) : options_(options) {
  if (options_.worlds.empty()) throw ConfigError("objective", "worlds", "give at least one world");
  if (options_.circuits.size() != 1 && options_.circuits.size() != options_.worlds.size()) {
    throw ConfigError("objective", "circuits", "give one circuit, or one per world");
  }
  if (options_.repeats < 1) throw ConfigError("objective", "repeats", "must be at least 1");
  if (options_.trajectory != "online" && options_.trajectory != "revised") {
    throw ConfigError("objective", "trajectory", "must be online or revised");
  }
  wheelchair_sim::OdometryNoise::create(options_.noise);  // throws on an unknown name
  for (std::size_t i = 0; i < options_.worlds.size(); ++i) {
    worlds_.push_back(wheelchair_sim::WorldLoader::load(options_.worlds[i]));
    const std::string& c = options_.circuits.size() == 1 ? options_.circuits[0] : options_.circuits[i];
    wheelchair_sim::Circuit::load(c, options_.model);  // parse once to fail fast
    circuits_.push_back(c);
  }
  slam_plugins::BackendRegistry::create(options_.slam.plugin)->configure(options_.slam);  // fail fast
  slam_plugins::PlacementObjective metric(options_.metric);  // validates the kind and weights
  (void)metric;
}

std::string SimSlamObjective::configJson() const {
  std::ostringstream slam;
  slam << YAML::Dump(options_.slam.params);
  const slam_plugins::SlamOptions& o = options_.slam.options;
  const slam_plugins::PlacementObjective::Options& m = options_.metric;
  JsonObject j;
  std::string worlds, circuits;
  for (const auto& w : options_.worlds) worlds += (worlds.empty() ? "" : ",") + w;
  for (const auto& c : circuits_) circuits += (circuits.empty() ? "" : ",") + c;
  j.add("worlds", worlds)
      .add("circuits", circuits)
      .add("plugin", options_.slam.plugin)
      .add("slam_params", slam.str())
      .add("slam_options", std::vector<double>{o.linear_update, o.angular_update, o.max_range, o.min_range,
                                               o.resolution, static_cast<double>(o.particles),
                                               o.use_odometry ? 1.0 : 0.0},
           "%.9g")
      .add("metric", m.kind)
      .add("metric_options", std::vector<double>{m.relation_delta_s, m.tolerance_s, m.ate_max_diff_s, m.min_coverage,
                                                 m.align_origin ? 1.0 : 0.0, m.global_every_s, m.w_relative,
                                                 m.w_rotation, m.w_global, m.w_ate},
           "%.9g")
      .add("trajectory", options_.trajectory)
      .add("repeats", options_.repeats)
      .add("seed", static_cast<uint64_t>(options_.seed))
      .add("noise", options_.noise)
      .add("sensor", std::vector<double>{options_.sensor.min_range, options_.sensor.rate_hz, options_.sensor.noise_std},
           "%.9g");
  return j.str();
}

SimSlamObjective::Recording SimSlamObjective::record(const std::vector<SensorMount>& mounts) const {
  auto circuit = wheelchair_sim::Circuit::load(circuits_[0], options_.model);
  wheelchair_sim::Simulation::Options sim_options;
  sim_options.seed = options_.seed;
  if (!circuit->start(sim_options.start) && !worlds_[0]->defaultStart(sim_options.start)) {
    throw ConfigError(options_.worlds[0], "start", "neither the circuit nor the world gives a start pose");
  }
  wheelchair_sim::Simulation sim(worlds_[0], options_.model, mounts, wheelchair_sim::OdometryNoise::create(options_.noise),
                                 sim_options);
  slam_plugins::SlamConfig slam_config = options_.slam;
  slam_config.options.seed = options_.seed;
  auto slam = slam_plugins::BackendRegistry::create(slam_config.plugin);
  slam->configure(slam_config);
  Drive drive;
  drive.slam = slam.get();
  wheelchair_sim::CircuitRunner::run(sim, *circuit, &drive);
  Recording r;
  r.start = sim_options.start;
  r.map = slam->map();
  r.slam = options_.trajectory == "online" ? drive.online : slam->trajectory();
  const wheelchair_hw::Pose2D to_map = sim_options.start.inverse();
  for (const StampedPose& p : drive.truth) r.truth.push_back({p.stamp, to_map * p.pose});
  return r;
}

Score SimSlamObjective::evaluate(const StateSpace& space, const PlacementState& state) const {
  return evaluateMounts(space.mounts(state, options_.sensor));
}

Score SimSlamObjective::evaluateMounts(const std::vector<SensorMount>& mounts) const {
  const auto t0 = std::chrono::steady_clock::now();
  Score score;
  double rpe = 0.0, rot = 0.0, ate = 0.0;
  const slam_plugins::PlacementObjective metric(options_.metric);
  try {
    for (int k = 0; k < options_.repeats; ++k) {
      const uint64_t seed = options_.seed + static_cast<uint64_t>(k);
      double value = 0.0;
      for (std::size_t w = 0; w < worlds_.size(); ++w) {
        auto circuit = wheelchair_sim::Circuit::load(circuits_[w], options_.model);
        wheelchair_sim::Simulation::Options sim_options;
        sim_options.seed = seed;
        if (!circuit->start(sim_options.start) && !worlds_[w]->defaultStart(sim_options.start)) {
          throw ConfigError(options_.worlds[w], "start", "neither the circuit nor the world gives a start pose");
        }
        wheelchair_sim::Simulation sim(worlds_[w], options_.model, mounts,
                                       wheelchair_sim::OdometryNoise::create(options_.noise), sim_options);
        slam_plugins::SlamConfig slam_config = options_.slam;
        slam_config.options.seed = seed;
        auto slam = slam_plugins::BackendRegistry::create(slam_config.plugin);
        slam->configure(slam_config);
        Drive drive;
        drive.slam = slam.get();
        wheelchair_sim::CircuitRunner::run(sim, *circuit, &drive);
        const slam_plugins::Trajectory truth(drive.truth);
        const slam_plugins::Trajectory estimate(options_.trajectory == "online" ? drive.online : slam->trajectory());
        const slam_plugins::ObjectiveResult r = metric.evaluate(truth, estimate);
        if (!r.valid) {
          score.ok = false;
          score.reason = options_.worlds[w] + ", seed " + std::to_string(seed) + ": " + r.reason;
          score.value = INFINITY;
          score.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          return score;
        }
        value += r.value / worlds_.size();
        rpe += r.relative.trans.mean / (worlds_.size() * options_.repeats);
        rot += r.relative.rot.mean / (worlds_.size() * options_.repeats);
        ate += r.ate.aligned.rmse / (worlds_.size() * options_.repeats);
      }
      score.per_seed.push_back(value);
    }
  } catch (const std::exception& e) {
    score.ok = false;
    score.reason = e.what();
    score.value = INFINITY;
    score.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return score;
  }
  const int n = static_cast<int>(score.per_seed.size());
  double mean = 0.0;
  for (double v : score.per_seed) mean += v / n;
  double var = 0.0;
  for (double v : score.per_seed) var += (v - mean) * (v - mean);
  score.value = mean;
  score.ci95 = n > 1 ? tQuantile(n) * std::sqrt(var / (n - 1) / n) : 0.0;
  score.rpe_trans = rpe;
  score.rpe_rot_deg = rot;
  score.ate_rmse = ate;
  score.repeats = n;
  score.ok = true;
  score.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return score;
}

}  // namespace placement_opt
