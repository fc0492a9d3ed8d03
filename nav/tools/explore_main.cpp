// explore: frontier exploration of a simulated world in lockstep (simulator,
// SLAM backend, costmap, explorer, navigator in one process). Prints the
// coverage as it goes and one JSON line at the end; with --out, writes the
// SLAM map there (map_server YAML + PGM).
//
//   explore [--world NAME] [--slam BACKEND] [--slam-config YAML] [--time-limit S]
//           [--seed N] [--planner grid|ompl] [--out BASE]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "wheelchair_hw/json_object.h"
#include "wheelchair_hw/map_file.h"
#include "wheelchair_hw/usage_error.h"
#include "wheelchair_nav/exploration_run.h"

int main(int argc, char** argv) {
  wheelchair_nav::ExplorationRun::Options o;
  o.slam.plugin = "particle_filter";
  std::string out;
  o.log = [](double t, const std::string& what) { std::fprintf(stderr, "t %7.1f s  %s\n", t, what.c_str()); };
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string k = argv[i];
      if (i + 1 >= argc) throw wheelchair_hw::UsageError(k + ": needs a value");
      const std::string v = argv[++i];
      if (k == "--world") o.world = v;
      else if (k == "--slam") o.slam.plugin = v;
      else if (k == "--slam-config") o.slam = slam_plugins::SlamConfig::load(v);
      else if (k == "--time-limit") {
        o.time_limit_s = std::atof(v.c_str());
        if (!(o.time_limit_s > 0.0)) throw wheelchair_hw::UsageError("--time-limit: must be > 0 s");
      } else if (k == "--seed") o.seed = std::strtoull(v.c_str(), nullptr, 10);
      else if (k == "--planner") {
        if (v != "grid" && v != "ompl") throw wheelchair_hw::UsageError("--planner: grid or ompl");
        o.navigator.use_grid_planner = v == "grid";
      } else if (k == "--out") out = v;
      else throw wheelchair_hw::UsageError("unknown option " + k);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "explore: %s\n", e.what());
    return 2;
  }
  wheelchair_nav::ExplorationRun::Result r;
  try {
    r = wheelchair_nav::ExplorationRun(o).run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "explore: %s\n", e.what());
    return 2;
  }
  for (const auto& s : r.coverage_curve) std::fprintf(stderr, "t %7.1f s  coverage %5.1f%%\n", s.t, 100.0 * s.share);
  if (!out.empty()) wheelchair_hw::MapFile::save(r.map, out);
  wheelchair_hw::JsonObject j;
  j.add("bench", "exploration").add("world", o.world).add("slam", o.slam.plugin).add("finish", r.finish);
  j.add("coverage", r.coverage, "%.4f").add("time_to_95_s", r.time_to_95_s, "%.1f").add("sim_s", r.sim_s, "%.1f");
  j.add("wall_s", r.wall_s, "%.2f").add("goals", r.goals).add("goals_reached", r.goals_reached);
  j.add("goals_aborted", r.goals_aborted).add("collisions", r.collisions);
  std::printf("%s\n", j.str().c_str());
  return 0;
}
