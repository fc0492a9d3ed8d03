// planner_bench: the global planners on random start/goal pairs in a world
// (default: the Intel lab). Pairs are free poses with random headings whose
// footprint fits, and which are surely feasible for the footprint (see below). For each OMPL
// algorithm: the share solved within the time limit, and the times; the grid
// A* and Dijkstra and the lattice planner beside them. Prints one JSON line per planner.
//
//   planner_bench [--world NAME|YAML] [--pairs N] [--seed S] [--time-limit S]
//                 [--algorithms informed_rrt_star,rrt_star,prm_star] [--feasible grid|lattice]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/json_object.h"
#include "wheelchair_hw/usage_error.h"
#include "wheelchair_nav/costmap.h"
#include "wheelchair_nav/grid_planner.h"
#include "wheelchair_nav/drivable_path.h"
#include "wheelchair_nav/lattice_planner.h"
#include "wheelchair_nav/ompl_planner.h"
#include "wheelchair_sim/world_loader.h"

using wheelchair_hw::Pose2D;
using wheelchair_nav::Costmap;
using wheelchair_nav::GridPlanner;
using wheelchair_nav::OmplPlanner;

namespace {

struct Arguments {
  std::string world = "intel";
  int pairs = 100;
  unsigned seed = 1;
  double time_limit = 0.5;
  std::vector<std::string> algorithms{"informed_rrt_star", "rrt_star", "prm_star"};
  // Which pairs count as feasible: "grid" (the grid path with the chair facing
  // along it fits) or "lattice" (the lattice planner finds a path in 5 s: any
  // pose pair a chair that turns on the spot and backs up can drive between).
  std::string feasible = "grid";
};

Arguments parse(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) throw wheelchair_hw::UsageError(k + ": needs a value");
    const std::string v = argv[++i];
    if (k == "--world") {
      a.world = v;
    } else if (k == "--pairs") {
      a.pairs = std::atoi(v.c_str());
      if (a.pairs < 1) throw wheelchair_hw::UsageError("--pairs: must be >= 1");
    } else if (k == "--seed") {
      a.seed = static_cast<unsigned>(std::strtoul(v.c_str(), nullptr, 10));
    } else if (k == "--time-limit") {
      a.time_limit = std::atof(v.c_str());
      if (!(a.time_limit > 0.0)) throw wheelchair_hw::UsageError("--time-limit: must be > 0");
    } else if (k == "--feasible") {
      if (v != "grid" && v != "lattice") throw wheelchair_hw::UsageError("--feasible: grid or lattice");
      a.feasible = v;
    } else if (k == "--algorithms") {
      a.algorithms.clear();
      std::stringstream ss(v);
      std::string name;
      while (std::getline(ss, name, ',')) {
        try {
          OmplPlanner::algorithmByName(name);
        } catch (const std::invalid_argument& e) {
          throw wheelchair_hw::UsageError(std::string("--algorithms: ") + e.what());
        }
        a.algorithms.push_back(name);
      }
    } else {
      throw wheelchair_hw::UsageError("unknown option " + k);
    }
  }
  return a;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * (v.size() - 1) + 0.5)];
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  std::string file;
  wheelchair_hw::OccupancyGrid map;
  try {
    args = parse(argc, argv);
    file = wheelchair_sim::WorldLoader::resolve(args.world);
    map = wheelchair_sim::WorldLoader::load(file)->referenceMap();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "planner_bench: %s\n", e.what());
    return 2;
  }
  Costmap::Options co;
  co.unknown_as = Costmap::UnknownAs::kLethal;  // plan in the known building
  const Costmap costmap(map, co);

  // Pairs: free poses the footprint fits, connected for the grid planner.
  std::mt19937 rng(args.seed);
  std::vector<std::size_t> free_cells;
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      if (costmap.cost(x, y) == 0) free_cells.push_back(map.index(x, y));
    }
  }
  if (free_cells.empty()) {
    std::fprintf(stderr, "planner_bench: %s: no free cell\n", file.c_str());
    return 2;
  }
  auto randomPose = [&] {
    while (true) {
      const std::size_t i = free_cells[std::uniform_int_distribution<std::size_t>(0, free_cells.size() - 1)(rng)];
      double x = 0, y = 0;
      costmap.cellToWorld(static_cast<int>(i % map.width()), static_cast<int>(i / map.width()), x, y);
      const Pose2D p{x, y, std::uniform_real_distribution<double>(-M_PI, M_PI)(rng)};
      if (!costmap.footprintInCollision(p)) return p;
    }
  };
  // A pair counts when it is surely feasible for the footprint: the grid
  // path, the chair facing along it, is collision-free, and so is turning on
  // the spot from the start heading onto it and from it to the goal heading.
  const GridPlanner astar;
  auto turnIsFree = [&](double x, double y, double from, double to) {
    return wheelchair_nav::DrivablePath::turnFree(costmap, x, y, from, to);
  };
  wheelchair_nav::LatticePlanner::Options certify_options;
  certify_options.time_limit_s = 5.0;
  certify_options.allow_unknown = false;
  const wheelchair_nav::LatticePlanner certify(certify_options);
  auto surelyFeasible = [&](const Pose2D& s, const Pose2D& g) {
    if (args.feasible == "lattice") return certify.plan(costmap, s, g).ok;
    const GridPlanner::Result r = astar.plan(costmap, s, g);
    if (!r.ok || r.path.size() < 3) return false;
    std::vector<Pose2D> along = r.path;
    for (std::size_t i = 0; i + 1 < along.size(); ++i) {
      along[i].theta = std::atan2(r.path[i + 1].y - r.path[i].y, r.path[i + 1].x - r.path[i].x);
    }
    along.back().theta = along[along.size() - 2].theta;
    for (std::size_t i = 0; i < along.size(); ++i) {
      if (costmap.footprintInCollision(along[i])) return false;
      if (i > 0 && !turnIsFree(along[i].x, along[i].y, along[i - 1].theta, along[i].theta)) return false;
    }
    return turnIsFree(s.x, s.y, s.theta, along.front().theta) && turnIsFree(g.x, g.y, along.back().theta, g.theta);
  };
  std::vector<std::pair<Pose2D, Pose2D>> pairs;
  int tries = 0, connected = 0;
  while (static_cast<int>(pairs.size()) < args.pairs && tries < 200 * args.pairs) {
    ++tries;
    const Pose2D s = randomPose(), g = randomPose();
    if (std::hypot(g.x - s.x, g.y - s.y) < 2.0) continue;
    if (!astar.plan(costmap, s, g).ok) continue;
    ++connected;
    if (surelyFeasible(s, g)) pairs.emplace_back(s, g);
  }
  std::fprintf(stderr, "planner_bench: %s, %zu surely feasible pairs (%s; %d drawn, %d connected on the grid)\n",
               file.c_str(), pairs.size(), args.feasible.c_str(), tries, connected);

  for (const char* name : {"grid_astar", "grid_dijkstra"}) {
    GridPlanner::Options o;
    o.algorithm = std::string(name) == "grid_astar" ? GridPlanner::Algorithm::kAStar : GridPlanner::Algorithm::kDijkstra;
    const GridPlanner planner(o);
    std::vector<double> times, lengths;
    int solved = 0;
    for (const auto& p : pairs) {
      const GridPlanner::Result r = planner.plan(costmap, p.first, p.second);
      times.push_back(r.time_s);
      if (r.ok) {
        ++solved;
        lengths.push_back(r.length_m);
      }
    }
    wheelchair_hw::JsonObject j;
    j.add("bench", "planner").add("world", args.world).add("planner", name).add("pairs", static_cast<int>(pairs.size()));
    j.add("solved_share", pairs.empty() ? 0.0 : double(solved) / pairs.size(), "%.3f");
    j.add("median_s", median(times), "%.4f").add("p95_s", percentile(times, 0.95), "%.4f");
    j.add("median_length_m", median(lengths), "%.2f");
    std::printf("%s\n", j.str().c_str());
  }
  {
    wheelchair_nav::LatticePlanner::Options o;
    o.time_limit_s = args.time_limit;
    o.allow_unknown = false;
    const wheelchair_nav::LatticePlanner planner(o);
    std::vector<double> times, lengths, rates;
    int solved = 0;
    for (const auto& p : pairs) {
      const wheelchair_nav::LatticePlanner::Result r = planner.plan(costmap, p.first, p.second);
      times.push_back(r.time_s);
      if (r.time_s > 0.01) rates.push_back(r.expanded / r.time_s);
      if (r.ok) {
        ++solved;
        lengths.push_back(r.length_m);
      }
    }
    wheelchair_hw::JsonObject j;
    j.add("bench", "planner").add("world", args.world).add("planner", "lattice").add("pairs", static_cast<int>(pairs.size()));
    j.add("time_limit_s", args.time_limit, "%.2f");
    j.add("solved_share", pairs.empty() ? 0.0 : double(solved) / pairs.size(), "%.3f");
    j.add("median_s", median(times), "%.4f").add("p95_s", percentile(times, 0.95), "%.4f");
    j.add("median_length_m", median(lengths), "%.2f");
    // Lattice states expanded per second, over the plans that took 10 ms or more.
    j.add("median_expansions_per_s", median(rates), "%.0f");
    std::printf("%s\n", j.str().c_str());
    std::fflush(stdout);
  }
  for (const std::string& name : args.algorithms) {
    OmplPlanner::Options o;
    o.algorithm = OmplPlanner::algorithmByName(name);
    o.time_limit_s = args.time_limit;
    o.allow_unknown = false;
    const OmplPlanner planner(o);
    std::vector<double> times, firsts, lengths;
    int solved = 0;
    for (const auto& p : pairs) {
      const OmplPlanner::Result r = planner.plan(costmap, p.first, p.second);
      times.push_back(r.time_s);
      if (r.ok && r.time_s <= args.time_limit + 0.02) {
        ++solved;
        firsts.push_back(r.first_solution_s);
        lengths.push_back(r.length_m);
      }
    }
    wheelchair_hw::JsonObject j;
    j.add("bench", "planner").add("world", args.world).add("planner", name).add("pairs", static_cast<int>(pairs.size()));
    j.add("time_limit_s", args.time_limit, "%.2f");
    j.add("solved_share", pairs.empty() ? 0.0 : double(solved) / pairs.size(), "%.3f");
    j.add("median_s", median(times), "%.4f").add("p95_s", percentile(times, 0.95), "%.4f");
    j.add("median_first_solution_s", median(firsts), "%.4f");
    j.add("median_length_m", median(lengths), "%.2f");
    std::printf("%s\n", j.str().c_str());
    std::fflush(stdout);
  }
  return 0;
}
