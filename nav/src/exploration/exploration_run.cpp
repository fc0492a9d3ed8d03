#include "wheelchair_nav/exploration_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "slam_plugins/backend_registry.h"
#include "wheelchair_hw/sensor_config.h"
#include "wheelchair_nav/map_padding.h"
#include "wheelchair_nav/reachable_area.h"
#include "wheelchair_sim/simulation_setup.h"

namespace wheelchair_nav {

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;
using wheelchair_hw::Scan;
using wheelchair_hw::StampedPose;

namespace {
double wallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

ExplorationRun::Options::Options() {
  // Exploration goals lie at the edge of the known map: plan through unknown space.
  navigator.use_grid_planner = true;
  navigator.grid.allow_unknown = true;
  navigator.planner.allow_unknown = true;
  // The lattice planner by a budget of states, not of wall time: the same run on any machine.
  navigator.lattice.max_expansions = 60000;
  navigator.lattice.time_limit_s = 10.0;
  // Goals chosen by what they show of the unknown (docs/nav_results.md, sixteenth session).
  explorer.view_gain_scale = 0.3;
}

std::vector<uint8_t> ExplorationRun::coverageCells(const OccupancyGrid& world, const std::vector<uint8_t>& reachable,
                                                   const OccupancyGrid& map, const Pose2D& map_in_world) {
  std::vector<uint8_t> cells(reachable.size(), kUnreachable);
  const Pose2D to_map = map_in_world.inverse();
  for (int y = 0; y < world.height(); ++y) {
    for (int x = 0; x < world.width(); ++x) {
      const std::size_t i = world.index(x, y);
      if (i >= reachable.size() || !reachable[i]) continue;
      cells[i] = kMissed;
      double mx = 0, my = 0;
      to_map.transformPoint(world.centreX(x), world.centreY(y), mx, my);
      int cx = 0, cy = 0;
      if (map.width() == 0 || !map.cellOf(mx, my, cx, cy)) continue;
      const int8_t v = map.at(cx, cy);
      if (v >= 0 && v < 50) cells[i] = kMapped;
    }
  }
  return cells;
}

double ExplorationRun::coverage(const OccupancyGrid& world, const std::vector<uint8_t>& reachable,
                                std::size_t reachable_count, const OccupancyGrid& map, const Pose2D& map_in_world) {
  if (reachable_count == 0 || map.width() == 0) return 0.0;
  const std::vector<uint8_t> cells = coverageCells(world, reachable, map, map_in_world);
  const std::size_t mapped = static_cast<std::size_t>(std::count(cells.begin(), cells.end(), kMapped));
  return static_cast<double>(mapped) / static_cast<double>(reachable_count);
}

ExplorationRun::Result ExplorationRun::run() const {
  const double wall0 = wallNow();
  const Options& o = options_;
  wheelchair_sim::SimulationSetup::Options so;
  so.world = o.world;
  so.sensors = o.sensors;
  if (o.max_range_m > 0.0) {
    const wheelchair_hw::WheelchairModel model;
    so.mounts = o.sensors.empty() ? wheelchair_hw::SensorConfig::defaults(model)
                                  : wheelchair_hw::SensorConfig::load(o.sensors, model);
    for (wheelchair_hw::SensorMount& m : so.mounts) m.max_range = o.max_range_m;
  }
  so.noise = o.noise;
  so.seed = o.seed;
  wheelchair_sim::SimulationSetup setup(so);
  wheelchair_sim::Simulation& sim = setup.simulation();
  const Pose2D start = setup.start();

  std::unique_ptr<slam_plugins::SlamBackend> slam = slam_plugins::BackendRegistry::create(o.slam.plugin);
  slam_plugins::SlamConfig slam_config = o.slam;
  if (o.max_range_m > 0.0) slam_config.options.max_range = o.max_range_m;
  slam->configure(slam_config);

  Result r;
  r.world_file = setup.worldFile();
  r.start = start;
  r.sensors = sim.sensors();
  const OccupancyGrid& world = setup.world()->referenceMap();
  const double cell_m2 = world.resolution() * world.resolution();
  ReachableArea::Options area_options;
  area_options.footprint = setup.model().footprint;
  const ReachableArea::Result area = ReachableArea(area_options).compute(world, start);
  const std::vector<uint8_t>& reachable = area.area;
  r.reachable_cells = area.area_cells;
  r.reachable_m2 = static_cast<double>(r.reachable_cells) * cell_m2;
  const ReachableArea::Result connected = ReachableArea(ReachableArea::Options()).compute(world, start);
  r.connected_free_m2 = static_cast<double>(connected.area_cells) * cell_m2;

  Navigator navigator(o.navigator);
  Explorer::Options explorer_options = o.explorer;
  if (explorer_options.view.sensors.empty()) explorer_options.view.sensors = sim.sensors();
  Explorer explorer(explorer_options);
  std::unique_ptr<Costmap> costmap;
  OccupancyGrid map;
  std::vector<Scan> last_scans(sim.sensors().size());
  std::vector<bool> have_scan(sim.sensors().size(), false);
  const Pose2D to_map = start.inverse();

  wheelchair_hw::VelocityCommand command;
  double next_control = 0.0, next_map = 0.0, next_coverage = 0.0;
  double last_time = 0.0;
  Pose2D last_odometry;
  bool has_goal = false;
  std::string last_reason;
  Navigator::State last_state = Navigator::State::kIdle;
  auto sampleCoverage = [&](double t) {
    const double share = map.width() > 0 ? coverage(world, reachable, r.reachable_cells, map, start) : 0.0;
    r.coverage_curve.push_back({t, share});
    if (share >= 0.95 && r.time_to_95_s < 0.0) r.time_to_95_s = t;
    r.coverage = share;
  };

  int logged_collisions = 0;
  while (sim.time() < o.time_limit_s) {
    sim.step(command);
    const double t = sim.time();
    if (o.log && sim.collisions() > logged_collisions) {
      logged_collisions = sim.collisions();
      const Pose2D truth = to_map * sim.groundTruth();
      char text[200];
      std::snprintf(text, sizeof text, "contact %d at (%.2f, %.2f, %.2f) truly, command (%.2f m/s, %.2f rad/s), navigator %s",
                    logged_collisions, truth.x, truth.y, truth.theta, command.linear, command.angular,
                    Navigator::stateName(navigator.state()));
      o.log(t, text);
    }
    for (const Scan& scan : sim.scans()) {
      const double span = t - last_time;
      const double f = span > 0.0 ? std::min(1.0, std::max(0.0, (scan.stamp - last_time) / span)) : 1.0;
      const Pose2D step = last_odometry.between(sim.odometry());
      slam->addScan(scan, last_odometry * Pose2D(f * step.x, f * step.y, f * step.theta));
      r.slam_online.push_back({scan.stamp, slam->pose()});
      for (std::size_t i = 0; i < sim.sensors().size(); ++i) {
        if (sim.sensors()[i].name == scan.mount.name) {
          last_scans[i] = scan;
          have_scan[i] = true;
        }
      }
    }
    last_time = t;
    last_odometry = sim.odometry();
    r.truth.push_back({t, to_map * sim.groundTruth()});
    r.odometry.push_back({t, sim.odometry()});

    if (t + 1e-9 >= next_map && !r.slam_online.empty()) {
      next_map = t + o.map_period_s;
      const Pose2D now_pose = slam->mapToOdom() * sim.odometry();
      map = padToInclude(slam->map(), now_pose.x, now_pose.y, 2.0);
      if (!costmap) {
        costmap = std::make_unique<Costmap>(map, o.costmap);
      } else {
        costmap->setMap(map);
      }
    }
    if (t + 1e-9 >= next_coverage) {
      next_coverage = t + o.coverage_period_s;
      sampleCoverage(t);
    }
    if (t + 1e-9 < next_control || !costmap) continue;
    next_control = t + o.control_period_s;

    const Pose2D pose = slam->mapToOdom() * sim.odometry();
    std::vector<Costmap::Observation> observations;
    for (std::size_t i = 0; i < last_scans.size(); ++i) {
      if (have_scan[i]) observations.push_back(Costmap::observationFromScan(pose, last_scans[i]));
    }
    costmap->replaceObservations(observations);
    // The chair stands there; a recovering chair may also be touching (a map error traps it).
    costmap->clearFootprint(pose, navigator.state() == Navigator::State::kRecovering);

    const Navigator::State before = navigator.state();
    const Explorer::Decision d = explorer.update(map, *costmap, pose, t, has_goal ? before : Navigator::State::kIdle);
    if (has_goal && before == Navigator::State::kSucceeded) ++r.goals_reached;
    if (has_goal && before == Navigator::State::kAborted) ++r.goals_aborted;
    if (has_goal && (before == Navigator::State::kSucceeded || before == Navigator::State::kAborted)) has_goal = false;
    if (o.log && d.reason != last_reason) {
      o.log(t, "explorer: " + d.reason + " (" + std::to_string(d.frontiers) + " frontiers)");
      last_reason = d.reason;
    }
    if (d.kind == Explorer::Decision::Kind::kDone) {
      r.finish = d.reason;
      break;
    }
    if (d.kind == Explorer::Decision::Kind::kNewGoal) {
      std::string why;
      ++r.goals;
      has_goal = navigator.setGoal(d.goal, pose, t, *costmap, why);
      if (o.log) {
        char text[160];
        std::snprintf(text, sizeof text, "goal (%.2f, %.2f) from (%.2f, %.2f): %s", d.goal.x, d.goal.y, pose.x, pose.y,
                      !has_goal || navigator.state() == Navigator::State::kRecovering
                          ? why.c_str()
                          : (navigator.onLatticePath() ? "planned (lattice)" : "planned"));
        o.log(t, text);
      }
      // A rejected goal: the explorer sees the abort next step and blacklists
      // it, and it is counted as aborted then.
      if (!has_goal) has_goal = true;
    }
    const Navigator::Output nav = navigator.update(pose, t, sim.odometryVelocity(), t, o.control_period_s, *costmap);
    command = nav.command;
    if (r.commands.empty() || r.commands.back().command.linear != command.linear ||
        r.commands.back().command.angular != command.angular) {
      r.commands.push_back({t, command});
    }
    if (o.log && nav.state != last_state) {
      const Pose2D truth = to_map * sim.groundTruth();
      char where[96];
      std::snprintf(where, sizeof where, " at (%.2f, %.2f, %.2f), truly (%.2f, %.2f, %.2f)", pose.x, pose.y, pose.theta,
                    truth.x, truth.y, truth.theta);
      o.log(t, std::string("navigator: ") + Navigator::stateName(nav.state) + (nav.reason.empty() ? "" : ": " + nav.reason) +
                   where);
    }
    last_state = nav.state;
  }
  if (r.finish.empty()) r.finish = "time limit";
  map = slam->map();
  r.slam_revised = slam->trajectory();
  r.slam_cost = slam->cost();
  sampleCoverage(sim.time());
  r.coverage_of_connected = coverage(world, connected.area, connected.area_cells, map, start);
  r.world = world;
  r.reachable = reachable;
  r.map = map;
  r.sim_s = sim.time();
  r.collisions = sim.collisions();
  r.stuck_s = stuckSeconds(r.truth);
  r.wall_s = wallNow() - wall0;
  return r;
}

double ExplorationRun::stuckSeconds(const std::vector<StampedPose>& path, double radius_m, double min_s) {
  // The union of the windows [t, t + min_s] whose poses all lie within radius_m of the first.
  double total = 0.0, covered_until = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const StampedPose& from = path[i];
    const double end = from.stamp + min_s;
    std::size_t k = i + 1;
    while (k < path.size() && path[k].stamp <= end &&
           std::hypot(path[k].pose.x - from.pose.x, path[k].pose.y - from.pose.y) <= radius_m) {
      ++k;
    }
    const bool whole_window = k == path.size() ? path.back().stamp >= end : path[k].stamp > end;
    if (!whole_window) continue;
    total += end - std::max(from.stamp, covered_until);
    covered_until = end;
  }
  return total;
}

}  // namespace wheelchair_nav
