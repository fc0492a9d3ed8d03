// explore: frontier exploration of a simulated world in lockstep (simulator,
// SLAM backend, costmap, explorer, navigator in one process). Prints the
// coverage as it goes and one JSON line at the end (coverage, SLAM errors
// against the ground truth, CPU and memory; stuck_s, the time in spells of a
// minute or more the chair spent within 0.5 m of one place). Exit 2 on bad input.
//
//   explore [--world NAME] [--slam BACKEND] [--slam-config YAML] [--time-limit S]
//           [--seed N] [--planner grid|ompl|lattice] [--plan-time S] [--replan-time S] [--guide-fallback on|off]
//           [--lattice-fallback on|off] [--lattice-reverse on|off] [--lattice-expansions N]
//           [--lattice-rotation-cost M] [--lattice-spot-turn RAD]
//           [--recover-when-out-of-time on|off] [--keep-current-path on|off]
//           [--shorter-lookahead on|off] [--align-when-blocked on|off] [--creep-speed V]
//           [--frontier-distance straight|path|goal] [--reachable-goals on|off]
//           [--max-range M] [--sensors YAML] [--noise thesis|probabilistic|none]
//           [--potential-scale K] [--gain-scale K] [--min-frontier-size M] [--switch-margin K]
//           [--view-gain K] [--view-range M] [--side-slack M] [--out DIR]
//
// --plan-time: the OMPL planner's limit per goal plan (wall s; default 0.5);
// --replan-time: its limit for the replans while following (default: --plan-time).
// --guide-fallback: OMPL out of time takes the grid path when the footprint fits
// all along it (default on).
// --lattice-fallback: then the lattice planner's path (default on).
// --lattice-reverse: whether the lattice planner's paths may back up (default on).
// --lattice-expansions: the lattice planner's budget per plan in states
// expanded (default 60000; its time limit is then a 10 s safety net), so that
// its paths do not depend on the machine's speed or load; 0: its time limit
// alone (0.5 s), as on the chair.
// --lattice-rotation-cost: its cost of turning on the spot (m per rad; default 0.5);
// --lattice-spot-turn: its smallest turn made on the spot (rad; default 0.2).
// --recover-when-out-of-time off: a blocked path whose replan runs out of the
// planner's budget aborts the goal at once instead of recovering (default on).
// --keep-current-path on: a periodic replan's path replaces the current one only
// when that is blocked or the new one is 2 s quicker to drive (default off).
// --shorter-lookahead off: a controller arc that collides stops the chair at
// once (default on: it first aims at nearer points of the path).
// --align-when-blocked off: nor does it then turn to the path's heading when
// it is on the path but turned off it (default on).
// --creep-speed: nor, so aligned, creep along the path at V m/s while the path's
// next 0.3 m are clear (default 0.1; 0: never).
// --frontier-distance: what a frontier's cost counts as its distance: straight
// (the default, explore_lite's), the straight line to it; path, the way to it
// through the map's free cells; goal, the way to its goal through the costmap
// (it turns --reachable-goals on).
// --reachable-goals on: goals only where the chair's centre can get to through
// the costmap's open cells (default off).
// --noise: the simulator's odometry noise model (default thesis; the LiDARs'
// noise is in --sensors).
// --potential-scale, --gain-scale, --min-frontier-size: the frontier cost, as explore_lite's.
// --view-gain: next best view, a frontier's cost less K per m2 of unknown space
// the chair's LiDARs would see from its goal, up to --view-range (default 6 m),
// and a goal kept while its frontier is there (default 0.3; 0: explore_lite's choice).
// --side-slack: the costmap footprint's sides moved in by M for driving (turns
// on the spot keep the whole footprint; Costmap::Options::side_slack_m).
// --switch-margin: another frontier replaces the goal's only when its cost is lower by this much.
//
// With --out, DIR gets the SLAM map (map.yaml/.pgm, map.png), path.png (SLAM,
// ground truth, odometry), the trajectories in the world frame as TUM files
// (trajectory.tum: the backend's revised one, trajectory_online.tum,
// ground_truth.tum, odometry.tum), the drive as route.yaml + cmd_vel.txt (a
// wheelchair_sim cmd_vel_replay circuit: run_circuit replays it bit for bit)
// with sensors.yaml, coverage.csv, resources.csv and metrics.json, and
// coverage.png: the world with its reachable free area green where the SLAM map
// shows it free at the end, red where it does not, and the true path.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "slam_plugins/ate.h"
#include "slam_plugins/global_error.h"
#include "slam_plugins/mrpt_backends.h"
#include "slam_plugins/relative_error.h"
#include "slam_plugins/resource_sampler.h"
#include "slam_plugins/trajectory.h"
#include "wheelchair_hw/atomic_file.h"
#include "wheelchair_hw/json_object.h"
#include "wheelchair_hw/make_directories.h"
#include "wheelchair_hw/map_file.h"
#include "wheelchair_hw/map_picture.h"
#include "wheelchair_hw/sensor_config.h"
#include "wheelchair_hw/tum_file.h"
#include "wheelchair_hw/usage_error.h"
#include "wheelchair_nav/exploration_run.h"
#include "wheelchair_sim/odometry_noise.h"

namespace {

constexpr wheelchair_hw::MapPicture::Colour kCoverageMapped{40, 180, 40};
constexpr wheelchair_hw::MapPicture::Colour kCoverageMissed{230, 30, 30};

using wheelchair_hw::JsonObject;
using wheelchair_hw::StampedPose;
using wheelchair_nav::ExplorationRun;

std::vector<StampedPose> inWorld(const std::vector<StampedPose>& poses, const wheelchair_hw::Pose2D& start) {
  std::vector<StampedPose> out = poses;
  for (StampedPose& p : out) p.pose = start * p.pose;
  return out;
}

struct Scores {
  slam_plugins::RelativeErrorResult rpe, rpe_online;
  slam_plugins::GlobalErrorResult global;
  slam_plugins::AteResult ate;
};

// The dissertation's metrics in the world frame (the SLAM map frame sits at the
// true start, so no alignment): relative errors every 0.5 s of ground truth,
// global error per axis, and ATE.
Scores score(const ExplorationRun::Result& r) {
  Scores s;
  const slam_plugins::Trajectory truth(inWorld(r.truth, r.start));
  const slam_plugins::Trajectory revised(inWorld(r.slam_revised, r.start));
  const slam_plugins::Trajectory online(inWorld(r.slam_online, r.start));
  if (r.slam_revised.empty() || r.truth.empty()) return s;
  const slam_plugins::RelativeError relative;
  s.rpe = relative.evaluate(truth, revised);
  s.rpe_online = relative.evaluate(truth, online);
  s.global = slam_plugins::GlobalError().evaluate(truth, revised);
  s.ate = slam_plugins::AbsoluteTrajectoryError().evaluate(truth, revised);
  return s;
}

void writeOutputs(const std::string& dir, const ExplorationRun::Result& r, const std::string& metrics,
                  const slam_plugins::ResourceSampler& sampler) {
  wheelchair_hw::makeDirectories(dir);
  const std::string base = dir + "/";
  if (r.map.width() > 0) {
    wheelchair_hw::MapFile::save(r.map, base + "map");
    wheelchair_hw::MapPicture(r.map).write(base + "map.png");
    wheelchair_hw::MapPicture path(r.map);  // in the SLAM map frame
    path.drawPath(r.odometry, wheelchair_hw::MapPicture::kOdometry);
    path.drawPath(r.truth, wheelchair_hw::MapPicture::kGroundTruth);
    path.drawPath(r.slam_revised, wheelchair_hw::MapPicture::kSlam);
    path.write(base + "path.png");
  }
  if (!r.reachable.empty() && r.world.width() > 0) {
    // The world with the reachable free area tinted: green where the SLAM map shows it free, red where not.
    const std::vector<uint8_t> cells = ExplorationRun::coverageCells(r.world, r.reachable, r.map, r.start);
    wheelchair_hw::MapPicture picture(r.world);
    const double res = r.world.resolution();
    for (int y = 0; y < r.world.height(); ++y) {
      for (int x = 0; x < r.world.width(); ++x) {
        const uint8_t c = cells[r.world.index(x, y)];
        if (c == ExplorationRun::kUnreachable) continue;
        const double cx = r.world.centreX(x), cy = r.world.centreY(y);
        picture.tintRect(cx - 0.5 * res, cy - 0.5 * res, cx + 0.5 * res, cy + 0.5 * res,
                         c == ExplorationRun::kMapped ? kCoverageMapped : kCoverageMissed, 0.5);
      }
    }
    picture.drawPath(inWorld(r.truth, r.start), wheelchair_hw::MapPicture::kGroundTruth);
    picture.write(base + "coverage.png");
  }
  wheelchair_hw::TumFile::write(base + "trajectory.tum", inWorld(r.slam_revised, r.start));
  wheelchair_hw::TumFile::write(base + "trajectory_online.tum", inWorld(r.slam_online, r.start));
  wheelchair_hw::TumFile::write(base + "ground_truth.tum", inWorld(r.truth, r.start));
  wheelchair_hw::TumFile::write(base + "odometry.tum", inWorld(r.odometry, r.start));
  std::string commands = "# time linear angular: each holds until the next (simulated s, m/s, rad/s)\n";
  char line[96];
  for (const ExplorationRun::Command& c : r.commands) {
    std::snprintf(line, sizeof line, "%.10f %.17g %.17g\n", c.t, c.command.linear, c.command.angular);
    commands += line;
  }
  if (r.commands.empty()) commands += "0 0 0\n";
  wheelchair_hw::AtomicFile::write(base + "cmd_vel.txt", commands);
  char route[256];
  std::snprintf(route, sizeof route,
                "# The exploration's drive, for run_circuit --circuit (same world, sensors.yaml, noise and seed).\n"
                "type: cmd_vel_replay\nname: recorded_route\nstart: [%.17g, %.17g, %.17g]\nfile: cmd_vel.txt\n",
                r.start.x, r.start.y, r.start.theta);
  wheelchair_hw::AtomicFile::write(base + "route.yaml", route);
  wheelchair_hw::AtomicFile::write(base + "sensors.yaml", wheelchair_hw::SensorConfig::toYaml(r.sensors));
  std::string coverage = "t_s,coverage\n";
  for (const auto& c : r.coverage_curve) {
    std::snprintf(line, sizeof line, "%.1f,%.5f\n", c.t, c.share);
    coverage += line;
  }
  wheelchair_hw::AtomicFile::write(base + "coverage.csv", coverage);
  sampler.writeCsv(base + "resources.csv");
  wheelchair_hw::AtomicFile::write(base + "metrics.json", metrics + "\n");
}

}  // namespace

int main(int argc, char** argv) {
  ExplorationRun::Options o;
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
      else if (k == "--time-limit") o.time_limit_s = wheelchair_hw::UsageError::positiveNumber(k, v);
      else if (k == "--plan-time") o.navigator.planner.time_limit_s = wheelchair_hw::UsageError::positiveNumber(k, v);
      else if (k == "--replan-time") o.navigator.replan_time_limit_s = wheelchair_hw::UsageError::positiveNumber(k, v);
      else if (k == "--potential-scale") o.explorer.frontiers.potential_scale = wheelchair_hw::UsageError::nonNegativeNumber(k, v);
      else if (k == "--switch-margin") o.explorer.switch_margin = wheelchair_hw::UsageError::nonNegativeNumber(k, v);
      else if (k == "--side-slack") o.costmap.side_slack_m = wheelchair_hw::UsageError::nonNegativeNumber(k, v);
      else if (k == "--gain-scale") o.explorer.frontiers.gain_scale = wheelchair_hw::UsageError::nonNegativeNumber(k, v);
      else if (k == "--view-gain") {
        o.explorer.view_gain_scale = wheelchair_hw::UsageError::nonNegativeNumber(k, v);
      } else if (k == "--view-range") {
        o.explorer.view.max_range_m = wheelchair_hw::UsageError::positiveNumber(k, v);
      }
      else if (k == "--frontier-distance") {
        if (v != "goal" && v != "straight" && v != "path") {
          throw wheelchair_hw::UsageError("--frontier-distance: straight, path or goal");
        }
        o.explorer.goal_path_distance = v == "goal";
        if (v == "goal") o.explorer.reachable_goals = true;
        o.explorer.frontiers.path_distance = v == "path";
      } else if (k == "--shorter-lookahead") {
        o.navigator.controller.shorter_lookahead = wheelchair_hw::UsageError::onOff(k, v);
      } else if (k == "--align-when-blocked") {
        o.navigator.controller.align_when_blocked = wheelchair_hw::UsageError::onOff(k, v);
      } else if (k == "--lattice-rotation-cost") {
        o.navigator.lattice.rotation_cost_m = wheelchair_hw::UsageError::nonNegativeNumber(k, v);
      } else if (k == "--keep-current-path") {
        o.navigator.keep_current_path = wheelchair_hw::UsageError::onOff(k, v);
      } else if (k == "--lattice-spot-turn") {
        o.navigator.lattice.spot_turn_rad = wheelchair_hw::UsageError::nonNegativeNumber(k, v);
      } else if (k == "--creep-speed") {
        o.navigator.controller.creep_speed = wheelchair_hw::UsageError::nonNegativeNumber(k, v);
      } else if (k == "--reachable-goals") {
        o.explorer.reachable_goals = wheelchair_hw::UsageError::onOff(k, v);
      } else if (k == "--min-frontier-size") o.explorer.frontiers.min_frontier_size = wheelchair_hw::UsageError::nonNegativeNumber(k, v);
      else if (k == "--max-range") o.max_range_m = wheelchair_hw::UsageError::positiveNumber(k, v);
      else if (k == "--sensors") o.sensors = v;
      else if (k == "--seed") o.seed = wheelchair_hw::UsageError::integer(k, v, 0);
      else if (k == "--noise") {
        try {
          wheelchair_sim::OdometryNoise::create(v);  // the simulator's own list of models
        } catch (const std::invalid_argument& e) {
          throw wheelchair_hw::UsageError("--noise: " + std::string(e.what()));
        }
        o.noise = v;
      } else if (k == "--guide-fallback") {
        o.navigator.planner.guide_fallback = wheelchair_hw::UsageError::onOff(k, v);
      } else if (k == "--lattice-fallback") {
        o.navigator.lattice_fallback = wheelchair_hw::UsageError::onOff(k, v);
      } else if (k == "--lattice-reverse") {
        o.navigator.lattice.allow_reverse = wheelchair_hw::UsageError::onOff(k, v);
      } else if (k == "--recover-when-out-of-time") {
        o.navigator.recover_when_out_of_time = wheelchair_hw::UsageError::onOff(k, v);
      } else if (k == "--lattice-expansions") {
        const long long n = wheelchair_hw::UsageError::integer(k, v, 0);
        if (n > 100000000) throw wheelchair_hw::UsageError(k + ": at most 100000000");
        o.navigator.lattice.max_expansions = static_cast<int>(n);
        if (n == 0) o.navigator.lattice.time_limit_s = wheelchair_nav::LatticePlanner::Options().time_limit_s;
      } else if (k == "--planner") {
        if (v != "grid" && v != "ompl" && v != "lattice") throw wheelchair_hw::UsageError("--planner: grid, ompl or lattice");
        o.navigator.use_grid_planner = v == "grid";
        o.navigator.use_lattice_planner = v == "lattice";
      } else if (k == "--out") out = v;
      else throw wheelchair_hw::UsageError("unknown option " + k);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "explore: %s\n", e.what());
    return 2;
  }
  slam_plugins::MrptBackends::registerAll();
  slam_plugins::ResourceSampler sampler;
  ExplorationRun::Result r;
  try {
    sampler.start();
    r = ExplorationRun(o).run();
    sampler.stop();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "explore: %s\n", e.what());
    return 2;
  }
  for (const auto& s : r.coverage_curve) std::fprintf(stderr, "t %7.1f s  coverage %5.1f%%\n", s.t, 100.0 * s.share);
  const Scores s = score(r);
  JsonObject j;
  j.add("bench", "exploration").add("world", o.world).add("slam", o.slam.plugin).add("finish", r.finish);
  j.add("coverage", r.coverage, "%.4f").add("reachable_m2", r.reachable_m2, "%.1f");
  j.add("coverage_of_connected", r.coverage_of_connected, "%.4f").add("connected_free_m2", r.connected_free_m2, "%.1f");
  j.add("time_to_95_s", r.time_to_95_s, "%.1f").add("sim_s", r.sim_s, "%.1f");
  j.add("wall_s", r.wall_s, "%.2f").add("goals", r.goals).add("goals_reached", r.goals_reached);
  j.add("goals_aborted", r.goals_aborted).add("collisions", r.collisions).add("stuck_s", r.stuck_s, "%.1f");
  j.add("trans_mean", s.rpe.trans.mean, "%.6g").add("trans_std", s.rpe.trans.std, "%.6g");
  j.add("rot_mean_deg", s.rpe.rot.mean, "%.6g").add("rot_std_deg", s.rpe.rot.std, "%.6g");
  j.add("global_x_mean", s.global.x.mean, "%.6g").add("global_x_std", s.global.x.std, "%.6g");
  j.add("global_y_mean", s.global.y.mean, "%.6g").add("global_y_std", s.global.y.std, "%.6g");
  j.add("ate_rmse", s.ate.aligned.rmse, "%.6g").add("ate_rmse_unaligned", s.ate.unaligned.rmse, "%.6g");
  j.add("mean_cpu_percent", sampler.meanCpuPercent(), "%.1f").add("peak_rss_mb", sampler.peakRssMb(), "%.1f");
  j.add("backend_memory_mb", r.slam_cost.memory_bytes / 1048576.0, "%.1f");
  if (!out.empty()) {
    JsonObject full;
    full.addRaw("summary", j.str());
    full.addRaw("rpe", s.rpe.json().str()).addRaw("rpe_online", s.rpe_online.json().str());
    full.addRaw("global", s.global.json().str()).addRaw("ate", s.ate.json().str());
    full.addRaw("resources", sampler.summaryJson().str());
    try {
      writeOutputs(out, r, full.str(), sampler);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "explore: %s\n", e.what());
      return 1;
    }
  }
  std::printf("%s\n", j.str().c_str());
  return 0;
}
