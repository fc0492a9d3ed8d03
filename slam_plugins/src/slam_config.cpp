#include "slam_plugins/slam_config.h"

#include "slam_plugins/backend_registry.h"

namespace slam_plugins {

using wheelchair_hw::ConfigReader;

ConfigReader SlamConfig::backendReader() const {
  return ConfigReader(source, params ? params : YAML::Node(YAML::NodeType::Map), plugin);
}

SlamConfig SlamConfig::load(const std::string& file) { return parse(ConfigReader::loadFile(file), file); }

SlamConfig SlamConfig::parse(const YAML::Node& root, const std::string& source) {
  ConfigReader r(source, root);
  // Common keys, plus one optional section per backend.
  const std::vector<std::string> backends = BackendRegistry::names();
  for (const auto& item : root) {
    const std::string key = item.first.as<std::string>();
    static const char* const kCommon[] = {"plugin", "linear_update", "angular_update", "max_range", "min_range",
                                          "resolution", "particles", "threads", "use_odometry", "seed"};
    bool known = std::find(backends.begin(), backends.end(), key) != backends.end();
    for (const char* c : kCommon) known = known || key == c;
    if (!known) {
      std::string list;
      for (const char* c : kCommon) list += std::string(list.empty() ? "" : ", ") + c;
      for (const auto& b : backends) list += ", " + b;
      r.fail(key, "unknown key (allowed: " + list + ")");
    }
  }
  SlamConfig c;
  c.source = source;
  c.plugin = r.text("plugin", c.plugin);
  if (std::find(backends.begin(), backends.end(), c.plugin) == backends.end()) {
    std::string list;
    for (const auto& b : backends) list += (list.empty() ? "" : ", ") + b;
    r.fail("plugin", "unknown backend '" + c.plugin + "' (known: " + list + ")");
  }
  SlamOptions& o = c.options;
  o.linear_update = r.number("linear_update", o.linear_update);
  o.angular_update = r.number("angular_update", o.angular_update);
  o.max_range = r.number("max_range", o.max_range);
  o.min_range = r.number("min_range", o.min_range);
  o.resolution = r.number("resolution", o.resolution);
  o.particles = r.integer("particles", o.particles);
  o.threads = r.integer("threads", o.threads);
  o.use_odometry = r.boolean("use_odometry", o.use_odometry);
  o.seed = static_cast<uint64_t>(r.integer("seed", static_cast<int>(o.seed)));
  if (o.linear_update < 0.0) r.fail("linear_update", "must be >= 0");
  if (o.angular_update < 0.0) r.fail("angular_update", "must be >= 0");
  if (o.min_range < 0.0) r.fail("min_range", "must be >= 0");
  if (!(o.max_range > o.min_range)) r.fail("max_range", "must be above min_range");
  if (!(o.resolution >= 0.005 && o.resolution <= 1.0)) r.fail("resolution", "must be in [0.005, 1] m");
  if (o.particles < 1 || o.particles > 10000) r.fail("particles", "must be in [1, 10000]");
  if (o.threads < 1 || o.threads > 256) r.fail("threads", "must be in [1, 256]");
  if (r.has(c.plugin)) {
    if (!root[c.plugin].IsMap()) r.fail(c.plugin, "expected a map of the backend's keys");
    c.params = root[c.plugin];
  }
  return c;
}

}  // namespace slam_plugins
