// The likelihood_field backend on simulated runs with known ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "slam_plugins/backend_registry.h"
#include "slam_plugins/likelihood_field_slam.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/test_scratch_dir.h"
#include "wheelchair_sim/circuit_runner.h"
#include "wheelchair_sim/simulation_setup.h"

using namespace slam_plugins;
using wheelchair_hw::Pose2D;

namespace {

struct RunResult {
  double ate_mean = 0.0;       // m, mean position error of the SLAM poses at the scan stamps
  double ate_max = 0.0;
  double heading_max = 0.0;    // rad
  double odometry_error = 0.0; // m, position error of odometry at the end
  std::vector<wheelchair_hw::StampedPose> trajectory;
  wheelchair_hw::OccupancyGrid map;
  std::shared_ptr<const wheelchair_sim::World> world;
  Pose2D start;  // the world pose of the SLAM map frame
  CostSummary cost;
  LikelihoodFieldSlam::Stats stats;
};

class Feeder : public wheelchair_sim::CircuitRunner::Listener {
 public:
  explicit Feeder(SlamBackend& slam) : slam_(slam) {}
  void onScan(const wheelchair_sim::Simulation& sim, const wheelchair_hw::Scan& scan) override {
    slam_.addScan(scan, sim.odometry());
    truth[scan.stamp] = sim.groundTruth();
  }
  std::map<double, Pose2D> truth;

 private:
  SlamBackend& slam_;
};

RunResult run(const std::string& world, const std::string& circuit, const SlamConfig& config,
              const std::string& noise = "thesis", uint64_t seed = 1) {
  wheelchair_sim::SimulationSetup::Options so;
  so.world = world;
  so.circuit = circuit;
  so.noise = noise;
  so.seed = seed;
  wheelchair_sim::SimulationSetup setup(so);
  LikelihoodFieldSlam slam;
  slam.configure(config);
  Feeder feeder(slam);
  wheelchair_sim::CircuitRunner::run(setup.simulation(), *setup.circuit(), &feeder);
  RunResult r;
  r.trajectory = slam.trajectory();
  // Odometry, and so the SLAM map frame, starts at zero at the start pose.
  const Pose2D start_inverse = setup.start().inverse();
  for (auto& t : feeder.truth) t.second = start_inverse * t.second;
  r.start = setup.start();
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& p : r.trajectory) {
    const auto it = feeder.truth.find(p.stamp);
    if (it == feeder.truth.end()) continue;
    const double e = std::hypot(p.pose.x - it->second.x, p.pose.y - it->second.y);
    sum += e;
    ++n;
    r.ate_max = std::max(r.ate_max, e);
    r.heading_max = std::max(r.heading_max, std::fabs(wheelchair_hw::normalizeAngle(p.pose.theta - it->second.theta)));
  }
  r.ate_mean = n ? sum / n : 1e9;
  const Pose2D truth = start_inverse * setup.simulation().groundTruth();
  const Pose2D& odom = setup.simulation().odometry();
  r.odometry_error = std::hypot(truth.x - odom.x, truth.y - odom.y);
  r.map = slam.map();
  r.world = setup.world();
  r.cost = slam.cost();
  r.stats = slam.stats();
  return r;
}

SlamConfig lfConfig() {
  SlamConfig c;
  c.plugin = "likelihood_field";
  return c;
}

// Share of the reference map's occupied cells that the SLAM map has occupied
// within `tolerance` m; `start` is the world pose of the SLAM map frame.
double wallRecall(const wheelchair_hw::OccupancyGrid& slam_map, const wheelchair_hw::OccupancyGrid& reference,
                  const Pose2D& start, double tolerance) {
  const Pose2D to_map = start.inverse();
  std::size_t walls = 0, found = 0;
  const int reach = static_cast<int>(std::ceil(tolerance / slam_map.resolution()));
  for (int cy = 0; cy < reference.height(); ++cy) {
    for (int cx = 0; cx < reference.width(); ++cx) {
      if (reference.at(cx, cy) != wheelchair_hw::OccupancyGrid::kOccupied) continue;
      int sx, sy;
      double mx, my;
      to_map.transformPoint(reference.centreX(cx), reference.centreY(cy), mx, my);
      if (!slam_map.cellOf(mx, my, sx, sy)) continue;
      // Only walls the SLAM saw at all (observed cells nearby).
      bool seen = false, hit = false;
      for (int dy = -reach; dy <= reach; ++dy) {
        for (int dx = -reach; dx <= reach; ++dx) {
          if (!slam_map.inside(sx + dx, sy + dy)) continue;
          const int8_t v = slam_map.at(sx + dx, sy + dy);
          seen = seen || v != wheelchair_hw::OccupancyGrid::kUnknown;
          hit = hit || v == wheelchair_hw::OccupancyGrid::kOccupied;
        }
      }
      if (!seen) continue;
      ++walls;
      found += hit ? 1 : 0;
    }
  }
  return walls ? static_cast<double>(found) / walls : 0.0;
}

}  // namespace

TEST(LikelihoodFieldSlam, IsRegisteredAndRejectsUnknownKeys) {
  auto b = BackendRegistry::create("likelihood_field");
  EXPECT_EQ(b->name(), "likelihood_field");
  SlamConfig c = lfConfig();
  c.params["max_distanse"] = 1.0;
  try {
    b->configure(c);
    FAIL() << "expected a ConfigError";
  } catch (const wheelchair_hw::ConfigError& e) {
    EXPECT_EQ(e.key(), "likelihood_field.max_distanse");
  }
  SlamConfig bad = lfConfig();
  bad.params["loss"] = "l1";
  try {
    b->configure(bad);
    FAIL() << "expected a ConfigError";
  } catch (const wheelchair_hw::ConfigError& e) {
    EXPECT_EQ(e.key(), "likelihood_field.loss");
  }
  SlamConfig good = lfConfig();
  good.params["loss"] = "huber";
  good.params["max_distance"] = 0.5;
  good.params["track_scans"] = false;
  LikelihoodFieldSlam s;
  s.configure(good);
  EXPECT_EQ(s.backendOptions().loss, "huber");
  EXPECT_DOUBLE_EQ(s.backendOptions().max_distance, 0.5);
  EXPECT_FALSE(s.backendOptions().track_scans);
}

TEST(LikelihoodFieldSlam, TracksTheSmallRoomCircuitWhereOdometryDrifts) {
  const RunResult r = run("small_room", "back_and_forth", lfConfig());
  // The thesis odometry (75 % scale error plus noise) is metres off by the end.
  EXPECT_GT(r.odometry_error, 1.0);
  EXPECT_LT(r.ate_mean, 0.1) << "max " << r.ate_max;
  EXPECT_LT(r.ate_max, 0.25);
  EXPECT_LT(r.heading_max, 0.1);
  EXPECT_GT(r.cost.integrations, 20u);
  EXPECT_LT(r.stats.refused, r.stats.matches / 20 + 1);
  EXPECT_GT(r.cost.memory_bytes, 0u);
  // The map shows the room's walls where they are.
  EXPECT_GT(wallRecall(r.map, r.world->referenceMap(), r.start, 0.1), 0.9);
  std::cout << "small_room: ATE mean " << r.ate_mean << " m, max " << r.ate_max << " m, heading max "
            << r.heading_max << " rad; odometry end error " << r.odometry_error << " m; "
            << r.cost.scans << " scans in " << r.cost.total_s << " s, "
            << double(r.stats.iterations) / std::max<uint64_t>(1, r.stats.matches) << " iterations per match\n";
}

TEST(LikelihoodFieldSlam, TracksWithoutOdometry) {
  SlamConfig c = lfConfig();
  c.options.use_odometry = false;
  const RunResult r = run("small_room", "back_and_forth", c);
  EXPECT_LT(r.ate_mean, 0.15) << "max " << r.ate_max;
  EXPECT_LT(r.heading_max, 0.15);
  std::cout << "small_room without odometry: ATE mean " << r.ate_mean << " m, max " << r.ate_max << " m\n";
}

TEST(LikelihoodFieldSlam, IsDeterministic) {
  SlamConfig c = lfConfig();
  const RunResult a = run("small_room", "back_and_forth", c, "thesis", 7);
  const RunResult b = run("small_room", "back_and_forth", c, "thesis", 7);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    ASSERT_EQ(a.trajectory[i].pose.x, b.trajectory[i].pose.x);
    ASSERT_EQ(a.trajectory[i].pose.y, b.trajectory[i].pose.y);
    ASSERT_EQ(a.trajectory[i].pose.theta, b.trajectory[i].pose.theta);
  }
  EXPECT_EQ(a.map.cells(), b.map.cells());
}

TEST(LikelihoodFieldSlam, TracksTheFreiburg079CorridorBuiltFromItsRadishLog) {
  // 20 m down the long corridor of the Freiburg 079 world (built from the
  // real log) and back, with the thesis odometry.
  const std::string circuit = wheelchair_hw::testing::scratchDir() + "/fr079_corridor.yaml";
  std::ofstream(circuit) << "type: back_and_forth\nfrom: [-12.0, 0.15]\nto: [7.0, 0.15]\nlaps: 1\n";
  const RunResult r = run("freiburg079", circuit, lfConfig());
  EXPECT_GT(r.odometry_error, 1.0);
  EXPECT_LT(r.ate_mean, 0.15) << "max " << r.ate_max;
  EXPECT_LT(r.ate_max, 0.4);
  EXPECT_LT(r.heading_max, 0.1);
  std::cout << "freiburg079 corridor: ATE mean " << r.ate_mean << " m, max " << r.ate_max << " m; odometry end error "
            << r.odometry_error << " m; " << r.cost.scans << " scans in " << r.cost.total_s << " s\n";
}

TEST(LikelihoodFieldSlam, TheChairsLiveConfigurationHoldsTheMatchToTheOdometry) {
  // config/chair.yaml, slam.launch's default: the odometry prior on; the other
  // backends read only their own sections of it.
  const SlamConfig chair = SlamConfig::load(std::string(SLAM_PLUGINS_CONFIG_DIR) + "/chair.yaml");
  LikelihoodFieldSlam slam;
  slam.configure(chair);
  EXPECT_DOUBLE_EQ(slam.backendOptions().odometry_sigma_xy, 0.01);
  EXPECT_DOUBLE_EQ(LikelihoodFieldSlam::Options().odometry_sigma_xy, 0.0);  // the benchmarks' default: off
  YAML::Node root = YAML::LoadFile(std::string(SLAM_PLUGINS_CONFIG_DIR) + "/chair.yaml");
  root["plugin"] = "particle_filter";  // as slam.launch plugin:=particle_filter sets it
  const SlamConfig other = SlamConfig::parse(root, "chair.yaml");
  std::unique_ptr<SlamBackend> pf = BackendRegistry::create("particle_filter");
  ASSERT_TRUE(pf);
  EXPECT_NO_THROW(pf->configure(other));
}
