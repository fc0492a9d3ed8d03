// objective_server: the objective of an optimisation config for an outside
// optimiser (the Optuna benchmark). Reads one state per stdin line, sensors
// separated by ';', each "s,yaw_offset_deg,fov_deg,range_m[,z_m,beams_per_deg]"
// with the orientation given relative to the side's outward normal; snaps it
// onto the state space's grids and prints one JSON line per state:
//   {"state", "objective", "ok", "reason", "cached", "wall_s"}
// With --store, evaluations are shared with (and kept in) an optimise run's
// SQLite store. Bad input: a message naming the option or line, exit 2.
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "placement_opt/evaluation_store.h"
#include "placement_opt/optimise_config.h"
#include "placement_opt/sim_slam_objective.h"
#include "placement_opt/state_space.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/json_object.h"

namespace {
const char* const kUsage =
    "usage: objective_server --config FILE [--store FILE]\n"
    "  stdin: one state per line: s,yaw_offset_deg,fov_deg,range_m[,z_m,beams_per_deg][;next sensor...]\n";

// Parses one line into genes; false (with why) on a malformed line.
bool parseState(const std::string& line, const placement_opt::StateSpace& space, placement_opt::PlacementState& out,
                std::string& why) {
  out.sensors.clear();
  std::stringstream sensors(line);
  std::string sensor;
  while (std::getline(sensors, sensor, ';')) {
    std::vector<double> v;
    std::stringstream fields(sensor);
    std::string field;
    while (std::getline(fields, field, ',')) {
      try {
        std::size_t used = 0;
        v.push_back(std::stod(field, &used));
        if (used != field.size() && field.find_first_not_of(" \t\r", used) != std::string::npos) throw 0;
      } catch (...) {
        why = "'" + field + "' is not a number";
        return false;
      }
    }
    if (v.size() != 4 && v.size() != 6) {
      why = "a sensor needs 4 or 6 comma-separated values, got " + std::to_string(v.size());
      return false;
    }
    placement_opt::SensorGene g;
    g.s = v[0];
    double lo = 0.0, hi = 0.0;
    space.yawLimits(g.s, lo, hi);
    g.yaw_deg = 0.5 * (lo + hi) + v[1];
    g.fov_deg = v[2];
    g.range_m = v[3];
    if (v.size() == 6) {
      g.z_m = v[4];
      g.beams_per_deg = v[5];
    }
    out.sensors.push_back(g);
  }
  if (static_cast<int>(out.sensors.size()) != space.options().sensors) {
    why = "expected " + std::to_string(space.options().sensors) + " sensors, got " + std::to_string(out.sensors.size());
    return false;
  }
  return true;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace placement_opt;
  std::string config_file, store_file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--config" || a == "--store") && i + 1 < argc) {
      (a == "--config" ? config_file : store_file) = argv[++i];
    } else if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      return 0;
    } else {
      std::cerr << "objective_server: unknown or incomplete option '" << a << "'\n" << kUsage;
      return 2;
    }
  }
  if (config_file.empty()) {
    std::cerr << "objective_server: --config is required\n" << kUsage;
    return 2;
  }
  std::unique_ptr<StateSpace> space;
  std::unique_ptr<SimSlamObjective> objective;
  std::unique_ptr<EvaluationStore> store;
  try {
    const OptimiseConfig config = OptimiseConfig::load(config_file);
    space.reset(new StateSpace(config.space, config.objective.model));
    objective.reset(new SimSlamObjective(config.objective));
    if (!store_file.empty()) store.reset(new EvaluationStore(store_file, objective->configJson()));
  } catch (const std::exception& e) {
    std::cerr << "objective_server: " << e.what() << "\n";
    return 2;
  }
  std::string line;
  for (std::size_t number = 1; std::getline(std::cin, line); ++number) {
    if (line.empty()) continue;
    PlacementState state;
    std::string why;
    if (!parseState(line, *space, state, why)) {
      std::cerr << "objective_server: stdin line " << number << ": " << why << "\n";
      return 2;
    }
    state = space->snap(state);
    wheelchair_hw::JsonObject j;
    j.add("state", state.key());
    const std::string invalid = space->check(state);
    if (!invalid.empty()) {
      j.add("objective", NAN).add("ok", false).add("reason", invalid).add("cached", false).add("wall_s", 0.0);
      std::cout << j.str() << std::endl;
      continue;
    }
    Score score;
    const bool cached = store && store->find(state.key(), score);
    if (!cached) {
      score = objective->evaluate(*space, state);
      if (store) store->put(state.key(), score);
    }
    j.add("objective", score.ok ? score.value : NAN)
        .add("ok", score.ok)
        .add("reason", score.reason)
        .add("cached", cached)
        .add("wall_s", score.wall_s, "%.4f");
    std::cout << j.str() << std::endl;
  }
  return 0;
}
