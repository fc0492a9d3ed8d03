#include "placement_opt/optimise_config.h"

#include <algorithm>

#include "placement_opt/optimiser.h"
#include "wheelchair_hw/config_reader.h"

namespace placement_opt {

using wheelchair_hw::ConfigError;
using wheelchair_hw::ConfigReader;

namespace {
StateSpace::Variable variable(const ConfigReader& parent, const std::string& key, StateSpace::Variable v) {
  if (!parent.has(key)) return v;
  const ConfigReader r = parent.child(key);
  r.allowOnly({"min", "max", "step", "fixed"});
  if (r.has("fixed")) {
    if (r.has("min") || r.has("max") || r.has("step")) r.fail("fixed", "give either fixed or min/max/step");
    v.free = false;
    v.fixed = r.number("fixed");
    return v;
  }
  v.free = true;
  v.min = r.number("min", v.min);
  v.max = r.number("max", v.max);
  v.step = r.number("step", v.step);
  if (!(v.min <= v.max)) r.fail("min", "min must not exceed max (inverted range)");
  if (!(v.step > 0.0)) r.fail("step", "must be > 0");
  return v;
}

std::vector<std::string> strings(const ConfigReader& r, const std::string& key, std::vector<std::string> fallback) {
  if (!r.has(key)) return fallback;
  const YAML::Node n = r.node()[key];
  std::vector<std::string> out;
  if (n.IsScalar()) return {n.Scalar()};
  if (!n.IsSequence()) r.fail(key, "expected a name or a list of names");
  for (const auto& item : n) {
    if (!item.IsScalar()) r.fail(key, "expected names");
    out.push_back(item.Scalar());
  }
  if (out.empty()) r.fail(key, "the list is empty");
  return out;
}
}  // namespace

OptimiseConfig OptimiseConfig::load(const std::string& file) { return parse(ConfigReader::readText(file), file); }

OptimiseConfig OptimiseConfig::parse(const std::string& text, const std::string& file) {
  const YAML::Node root = ConfigReader::parse(text, file);
  const ConfigReader top(file, root);
  top.allowOnly({"description", "space", "objective", "slam", "optimiser", "optimisers", "budget", "threshold", "model"});
  OptimiseConfig c;
  c.file = file;
  c.description = top.text("description", "");
  if (top.has("model")) {
    std::string model = top.text("model");
    if (!model.empty() && model[0] != '/') model = file.substr(0, file.find_last_of('/') + 1) + model;
    c.objective.model = wheelchair_hw::WheelchairModel::load(model);
  }

  // The state space.
  if (top.has("space")) {
    const ConfigReader s = top.child("space");
    s.allowOnly({"sensors", "perimeter", "orientation", "fov", "range", "z", "beams_per_deg", "forbidden",
                 "perimeter_step", "orientation_step"});
    StateSpace::Options& o = c.space;
    o.sensors = s.integer("sensors", o.sensors);
    if (o.sensors < 1 || o.sensors > 4) s.fail("sensors", "must be 1 to 4 (zero sensors cannot map)");
    o.s_step = s.number("perimeter_step", o.s_step);
    o.yaw_step = s.number("orientation_step", o.yaw_step);
    if (!(o.s_step > 0.0)) s.fail("perimeter_step", "must be > 0");
    if (!(o.yaw_step > 0.0)) s.fail("orientation_step", "must be > 0");
    // perimeter / orientation: true (free) or a fixed value.
    if (s.has("perimeter")) {
      const YAML::Node n = s.node()["perimeter"];
      bool free = true;
      if (n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "false")) {
        free = n.Scalar() == "true";
        if (!free) s.fail("perimeter", "give true (free) or a fixed perimeter coordinate");
      } else {
        o.free_s = false;
        o.fixed_s = s.number("perimeter");
      }
      if (free) o.free_s = true;
    }
    if (s.has("orientation")) {
      const YAML::Node n = s.node()["orientation"];
      if (n.IsScalar() && n.Scalar() == "true") {
        o.free_yaw = true;
      } else if (n.IsScalar() && n.Scalar() == "false") {
        s.fail("orientation", "give true (free) or a fixed orientation in degrees");
      } else {
        o.free_yaw = false;
        o.fixed_yaw = s.number("orientation");
      }
    }
    o.fov = variable(s, "fov", o.fov);
    o.range = variable(s, "range", o.range);
    o.z = variable(s, "z", o.z);
    o.beams_per_deg = variable(s, "beams_per_deg", o.beams_per_deg);
    if (s.has("forbidden")) {
      for (const auto& p : s.points("forbidden")) {
        if (!(p.first <= p.second)) s.fail("forbidden", "each zone is [from, to] with from <= to");
        o.forbidden.push_back(p);
      }
    }
  }

  // The objective.
  SimSlamObjective::Options& ob = c.objective;
  if (top.has("objective")) {
    const ConfigReader r = top.child("objective");
    r.allowOnly({"worlds", "circuits", "metric", "repeats", "seed", "trajectory", "noise", "global_every_s",
                 "min_coverage", "sensor", "weights"});
    ob.worlds = strings(r, "worlds", ob.worlds);
    ob.circuits = strings(r, "circuits", ob.circuits);
    if (ob.circuits.size() != 1 && ob.circuits.size() != ob.worlds.size()) {
      r.fail("circuits", "give one circuit, or one per world");
    }
    for (std::string& circuit : ob.circuits) {
      if (circuit.find('/') != std::string::npos && circuit[0] != '/') {
        circuit = file.substr(0, file.find_last_of('/') + 1) + circuit;
      }
    }
    ob.metric.kind = r.text("metric", ob.metric.kind);
    ob.repeats = r.integer("repeats", ob.repeats);
    if (ob.repeats < 1) r.fail("repeats", "must be at least 1");
    const int seed = r.integer("seed", 1);
    if (seed < 0) r.fail("seed", "must be >= 0");
    ob.seed = static_cast<uint64_t>(seed);
    ob.trajectory = r.text("trajectory", ob.trajectory);
    if (ob.trajectory != "online" && ob.trajectory != "revised") r.fail("trajectory", "must be online or revised");
    ob.noise = r.text("noise", ob.noise);
    if (ob.noise != "thesis" && ob.noise != "probabilistic" && ob.noise != "none") {
      r.fail("noise", "must be thesis, probabilistic or none");
    }
    ob.metric.global_every_s = r.number("global_every_s", 0.1);
    ob.metric.min_coverage = r.number("min_coverage", ob.metric.min_coverage);
    if (r.has("weights")) {
      const ConfigReader w = r.child("weights");
      w.allowOnly({"relative", "rotation", "global", "ate"});
      ob.metric.w_relative = w.number("relative", ob.metric.w_relative);
      ob.metric.w_rotation = w.number("rotation", ob.metric.w_rotation);
      ob.metric.w_global = w.number("global", ob.metric.w_global);
      ob.metric.w_ate = w.number("ate", ob.metric.w_ate);
    }
    if (r.has("sensor")) {
      const ConfigReader s = r.child("sensor");
      s.allowOnly({"rate_hz", "noise_std", "min_range"});
      ob.sensor.rate_hz = s.number("rate_hz", ob.sensor.rate_hz);
      ob.sensor.noise_std = s.number("noise_std", ob.sensor.noise_std);
      ob.sensor.min_range = s.number("min_range", ob.sensor.min_range);
      if (!(ob.sensor.rate_hz > 0.0)) s.fail("rate_hz", "must be > 0");
      if (ob.sensor.noise_std < 0.0) s.fail("noise_std", "must be >= 0");
      if (ob.sensor.min_range < 0.0) s.fail("min_range", "must be >= 0");
    }
  } else {
    ob.metric.global_every_s = 0.1;
  }
  ob.slam = slam_plugins::SlamConfig::parse(top.has("slam") ? root["slam"] : YAML::Node(YAML::NodeType::Map),
                                            file + " (slam)");

  // The optimiser(s).
  if (top.has("optimiser") && top.has("optimisers")) top.fail("optimisers", "give optimiser or optimisers, not both");
  std::vector<ConfigReader> entries;
  if (top.has("optimisers")) {
    entries = top.list("optimisers");
  } else if (top.has("optimiser")) {
    entries.push_back(top.child("optimiser"));
  }
  const std::vector<std::string> known = Optimiser::names();
  for (const ConfigReader& e : entries) {
    OptimiserEntry entry;
    entry.name = e.text("name");
    if (std::find(known.begin(), known.end(), entry.name) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      e.fail("name", "unknown optimiser '" + entry.name + "' (known: " + list + ")");
    }
    const int seed = e.integer("seed", 1);
    if (seed < 0) e.fail("seed", "must be >= 0");
    entry.seed = static_cast<uint64_t>(seed);
    entry.options = YAML::Clone(e.node());
    entry.options.remove("name");
    entry.options.remove("seed");
    c.optimisers.push_back(entry);
  }
  if (c.optimisers.empty()) c.optimisers.push_back({"hill_climber", 1, YAML::Node(YAML::NodeType::Map)});

  const int budget = top.integer("budget", static_cast<int>(c.budget));
  if (budget < 1) top.fail("budget", "must be at least 1");
  c.budget = static_cast<std::size_t>(budget);
  c.threshold = top.number("threshold", c.threshold);

  // The space's own checks (forbidden zones covering the perimeter, ...).
  try {
    StateSpace check(c.space, c.objective.model);
    (void)check;
  } catch (const std::invalid_argument& e) {
    throw ConfigError(file, "space", e.what());
  }
  return c;
}

}  // namespace placement_opt
