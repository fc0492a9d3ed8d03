// The graph backend: configuration, and simulated runs with known ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "slam_plugins/backend_registry.h"
#include "slam_plugins/graph_slam.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/test_scratch_dir.h"
#include "wheelchair_sim/circuit_runner.h"
#include "wheelchair_sim/simulation_setup.h"

using namespace slam_plugins;
using wheelchair_hw::Pose2D;

namespace {

// Once round the ring corridor of the Intel Research Lab world, counter-
// clockwise from the top corridor, and on past the start so that the chair
// sees its first submaps again (waypoints 2 m apart along a path that keeps
// at least 0.5 m from every wall).
const char* const kIntelRing =
    "type: waypoints\n"
    "name: intel_ring\n"
    "closed: false\n"
    "loops: 1\n"
    "waypoints: [[1.6, 0.1], [3.6, 0.15], [5.6, 0.4], [7.6, 0.35], [9.6, -1.05], [11.05, -2.9], [11.65, -4.9],\n"
    "  [12.45, -6.9], [12.7, -8.9], [12.9, -10.9], [13.05, -12.9], [13.05, -14.9], [12.95, -16.9],\n"
    "  [12.25, -18.8], [10.25, -18.65], [8.25, -18.8], [6.25, -18.85], [4.25, -18.6], [2.25, -18.65],\n"
    "  [0.25, -18.85], [-1.75, -19.0], [-3.75, -18.95], [-5.3, -16.95], [-5.6, -14.95], [-5.9, -12.95],\n"
    "  [-6.1, -10.95], [-6.2, -8.95], [-6.55, -6.95], [-6.5, -4.95], [-6.55, -2.95], [-5.3, -0.95],\n"
    "  [-3.3, 0.2], [-1.3, -0.05], [0.7, 0.05], [2.6, 0.12], [4.6, 0.3], [6.6, 0.4], [7.6, 0.35], [9.6, -1.05],\n"
    "  [11.05, -2.9], [11.65, -4.9], [12.45, -6.9], [12.7, -8.9]]\n";

std::string writeCircuit(const char* text) {
  const std::string path = wheelchair_hw::testing::scratchDir() + "/circuit.yaml";
  std::ofstream(path) << text;
  return path;
}

struct RunResult {
  double revised_ate = 0.0;  // m, mean position error of trajectory() at the scan stamps
  double online_ate = 0.0;   // m, of pose() right after each scan
  double revised_max = 0.0;
  double odometry_error = 0.0;  // m, at the end
  double path_length = 0.0;     // m, of the ground truth
  int collisions = 0;
  bool finished = false;
  std::size_t scans = 0;
  std::vector<wheelchair_hw::StampedPose> trajectory;
  wheelchair_hw::OccupancyGrid map;
  GraphSlam::Stats stats;
  CostSummary cost;
};

class Feeder : public wheelchair_sim::CircuitRunner::Listener {
 public:
  explicit Feeder(SlamBackend& slam) : slam_(slam) {}
  void onScan(const wheelchair_sim::Simulation& sim, const wheelchair_hw::Scan& scan) override {
    slam_.addScan(scan, sim.odometry());
    truth[scan.stamp] = sim.groundTruth();
    online[scan.stamp] = slam_.pose();
  }
  std::map<double, Pose2D> truth, online;

 private:
  SlamBackend& slam_;
};

RunResult run(const std::string& world, const std::string& circuit, const SlamConfig& config, uint64_t seed = 1) {
  wheelchair_sim::SimulationSetup::Options so;
  so.world = world;
  so.circuit = circuit;
  so.noise = "thesis";
  so.seed = seed;
  wheelchair_sim::SimulationSetup setup(so);
  GraphSlam slam;
  slam.configure(config);
  Feeder feeder(slam);
  const auto ran = wheelchair_sim::CircuitRunner::run(setup.simulation(), *setup.circuit(), &feeder);
  RunResult r;
  r.collisions = ran.collisions;
  r.finished = ran.finished;
  r.trajectory = slam.trajectory();
  // Odometry, and so the SLAM map frame, starts at zero at the start pose.
  const Pose2D start_inverse = setup.start().inverse();
  for (auto& t : feeder.truth) t.second = start_inverse * t.second;
  double sum_revised = 0.0, sum_online = 0.0;
  std::size_t n = 0;
  const Pose2D* previous = nullptr;
  for (const auto& p : r.trajectory) {
    const auto truth = feeder.truth.find(p.stamp);
    const auto online = feeder.online.find(p.stamp);
    if (truth == feeder.truth.end() || online == feeder.online.end()) continue;
    const double e = std::hypot(p.pose.x - truth->second.x, p.pose.y - truth->second.y);
    sum_revised += e;
    sum_online += std::hypot(online->second.x - truth->second.x, online->second.y - truth->second.y);
    r.revised_max = std::max(r.revised_max, e);
    if (previous) r.path_length += std::hypot(truth->second.x - previous->x, truth->second.y - previous->y);
    previous = &truth->second;
    ++n;
  }
  r.scans = n;
  r.revised_ate = n ? sum_revised / n : 1e9;
  r.online_ate = n ? sum_online / n : 1e9;
  const Pose2D truth = start_inverse * setup.simulation().groundTruth();
  const Pose2D& odom = setup.simulation().odometry();
  r.odometry_error = std::hypot(truth.x - odom.x, truth.y - odom.y);
  r.map = slam.map();
  r.stats = slam.stats();
  r.cost = slam.cost();
  return r;
}

SlamConfig graphConfig() {
  SlamConfig c;
  c.plugin = "graph";
  return c;
}

}  // namespace

TEST(GraphSlam, IsRegisteredAndRejectsUnknownKeysAndBadValues) {
  auto b = BackendRegistry::create("graph");
  EXPECT_EQ(b->name(), "graph");
  auto expectKey = [&](const char* key, const YAML::Node& value, const std::string& reported) {
    SlamConfig c = graphConfig();
    c.params[key] = value;
    try {
      b->configure(c);
      FAIL() << "expected a ConfigError for " << key;
    } catch (const wheelchair_hw::ConfigError& e) {
      EXPECT_EQ(e.key(), reported);
    }
  };
  expectKey("submap_scan", YAML::Node(10), "graph.submap_scan");
  expectKey("loop_loss", YAML::Node("tukey"), "graph.loop_loss");
  expectKey("loss", YAML::Node("l1"), "graph.loss");
  expectKey("loop_min_score", YAML::Node(1.5), "graph.loop_min_score");
  expectKey("local_search", YAML::Node("sometimes"), "graph.local_search");
  expectKey("loop_sigma_xy", YAML::Node(0.0), "graph.loop_sigma_xy");
  expectKey("submap_scans", YAML::Node(0), "graph.submap_scans");

  SlamConfig good = graphConfig();
  good.params["submap_scans"] = 20;
  good.params["loop_loss"] = "huber";
  good.params["local_search"] = "always";
  good.params["loop_closure"] = false;
  GraphSlam s;
  s.configure(good);
  EXPECT_EQ(s.backendOptions().submap_scans, 20);
  EXPECT_EQ(s.backendOptions().loop_loss, "huber");
  EXPECT_EQ(s.backendOptions().local_search, "always");
  EXPECT_FALSE(s.backendOptions().loop_closure);
  // Defaults are as documented.
  GraphSlam d;
  d.configure(graphConfig());
  EXPECT_EQ(d.backendOptions().submap_scans, GraphSlam::Options().submap_scans);
  EXPECT_EQ(d.backendOptions().loop_loss, "cauchy");
}

// Round the Intel ring with the dissertation's odometry noise: loop closure
// pulls the revised trajectory onto the ground truth, well below the online
// estimate's error before the corrections.
TEST(GraphSlam, LoopClosureRevisesTheTrajectoryBelowTheOnlineError) {
  const RunResult r = run("intel", writeCircuit(kIntelRing), graphConfig());
  std::cout << "intel ring: " << r.path_length << " m, " << r.scans << " scans, collisions " << r.collisions
            << "; odometry end error " << r.odometry_error << " m; ATE revised " << r.revised_ate << " m (max "
            << r.revised_max << "), online " << r.online_ate << " m; nodes " << r.cost.integrations << ", loop closures "
            << r.stats.loop_closures << " of " << r.stats.loop_searches << " searches, " << r.stats.optimizations
            << " optimisations; " << r.cost.total_s << " s in the backend\n";
  ASSERT_TRUE(r.finished);
  EXPECT_GT(r.path_length, 60.0);
  EXPECT_GT(r.odometry_error, 2.0);  // the thesis noise (75 % scale) drifts metres
  EXPECT_GT(r.stats.loop_closures, 5u);
  EXPECT_GT(r.stats.optimizations, 2u);
  EXPECT_LT(r.revised_ate, r.online_ate);
  EXPECT_LT(r.revised_ate, 0.15);
  EXPECT_LT(r.revised_max, 0.5);
  EXPECT_GT(r.map.width(), 0);
  EXPECT_GT(r.cost.memory_bytes, 0u);
}

// Scan matching alone (Hector-like): the constant-velocity guess carries local
// SLAM, and loop closure still revises the trajectory.
TEST(GraphSlam, MapsTheRingWithoutOdometry) {
  SlamConfig c = graphConfig();
  c.options.use_odometry = false;
  const RunResult r = run("intel", writeCircuit(kIntelRing), c);
  std::cout << "intel ring without odometry: ATE revised " << r.revised_ate << " m (max " << r.revised_max
            << "), online " << r.online_ate << " m; nodes " << r.cost.integrations << ", loop closures "
            << r.stats.loop_closures << "\n";
  EXPECT_GT(r.stats.loop_closures, 3u);
  EXPECT_LT(r.revised_ate, r.online_ate);
  EXPECT_LT(r.revised_ate, 0.3);
}

TEST(GraphSlam, IsDeterministic) {
  SlamConfig c = graphConfig();
  const std::string circuit = writeCircuit(kIntelRing);
  const RunResult a = run("intel", circuit, c, 3);
  const RunResult b = run("intel", circuit, c, 3);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    ASSERT_EQ(a.trajectory[i].pose.x, b.trajectory[i].pose.x);
    ASSERT_EQ(a.trajectory[i].pose.y, b.trajectory[i].pose.y);
    ASSERT_EQ(a.trajectory[i].pose.theta, b.trajectory[i].pose.theta);
  }
  EXPECT_EQ(a.map.cells(), b.map.cells());
}

// A chair that stops: its scans keep coming with the same odometry. The
// fallback search (made to fire on every scan here: a third of the beams see
// something that is not on the map) is skipped while the match stays where the
// chair stands.
TEST(GraphSlam, AParkedChairsScansAreNotSearchedOneByOne) {
  const char* const kShort =
      "type: waypoints\nname: short\nclosed: false\nloops: 1\nwaypoints: [[1.6, 0.1], [3.6, 0.15], [5.6, 0.4]]\n";
  const std::string circuit = writeCircuit(kShort);
  for (double tolerance : {0.0, 0.01}) {
    wheelchair_sim::SimulationSetup::Options so;
    so.world = "intel";
    so.circuit = circuit;
    so.noise = "thesis";
    wheelchair_sim::SimulationSetup setup(so);
    SlamConfig c = graphConfig();
    c.params["stationary_tolerance"] = tolerance;
    GraphSlam slam;
    slam.configure(c);
    struct Last : Feeder {
      using Feeder::Feeder;
      void onScan(const wheelchair_sim::Simulation& sim, const wheelchair_hw::Scan& scan) override {
        Feeder::onScan(sim, scan);
        last = scan;
        odometry = sim.odometry();
      }
      wheelchair_hw::Scan last;
      Pose2D odometry;
    } feeder(slam);
    wheelchair_sim::CircuitRunner::run(setup.simulation(), *setup.circuit(), &feeder);
    const uint64_t before = slam.stats().local_searches;
    const Pose2D parked = slam.pose();
    wheelchair_hw::Scan scan = feeder.last;
    // Something in view that is not on the map (every third beam at half its
    // range): the match's inlier fraction stays below local_search_trigger.
    for (std::size_t i = 0; i < scan.ranges.size(); i += 3) scan.ranges[i] *= 0.5f;
    for (int k = 1; k <= 100; ++k) {
      scan.stamp = feeder.last.stamp + 0.1 * k;
      slam.addScan(scan, feeder.odometry);
    }
    const uint64_t searches = slam.stats().local_searches - before;
    EXPECT_LT(std::hypot(slam.pose().x - parked.x, slam.pose().y - parked.y), 0.01);
    if (tolerance == 0.0) {
      EXPECT_GE(searches, 90u);  // one per scan
    } else {
      EXPECT_LE(searches, 5u);
    }
  }
}
