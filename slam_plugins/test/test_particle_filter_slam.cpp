// The particle_filter backend on simulated runs with known ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "slam_plugins/backend_registry.h"
#include "slam_plugins/particle_filter_slam.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_sim/circuit_runner.h"
#include "wheelchair_sim/simulation_setup.h"

using namespace slam_plugins;
using wheelchair_hw::Pose2D;

namespace {

// Called after every scan the backend integrated.
using OnIntegration = std::function<void(const ParticleFilterSlam&, double stamp)>;

struct RunResult {
  double ate_mean = 0.0;  // m, position error of the revised poses at the scan stamps
  double ate_max = 0.0;
  double heading_max = 0.0;  // rad
  double odometry_error = 0.0;  // m, of odometry at the end
  std::vector<wheelchair_hw::StampedPose> trajectory;
  std::vector<double> integrated_stamps;
  // At every integration: the reported pose and the truth (map frame).
  std::vector<std::pair<Pose2D, Pose2D>> online;
  wheelchair_hw::OccupancyGrid map;
  CostSummary cost;
  ParticleFilterSlam::Stats stats;
};

class Feeder : public wheelchair_sim::CircuitRunner::Listener {
 public:
  Feeder(ParticleFilterSlam& slam, OnIntegration on) : slam_(slam), on_(std::move(on)) {}
  void onScan(const wheelchair_sim::Simulation& sim, const wheelchair_hw::Scan& scan) override {
    if (slam_.addScan(scan, sim.odometry())) {
      stamps.push_back(scan.stamp);
      online.push_back({slam_.pose(), sim.groundTruth()});
      if (on_) on_(slam_, scan.stamp);
    }
    truth[scan.stamp] = sim.groundTruth();
  }
  std::map<double, Pose2D> truth;
  std::vector<double> stamps;
  std::vector<std::pair<Pose2D, Pose2D>> online;  // truth in the world

 private:
  ParticleFilterSlam& slam_;
  OnIntegration on_;
};

SlamConfig pfConfig(int particles = 30, int threads = 1, uint64_t seed = 1) {
  SlamConfig c;
  c.plugin = "particle_filter";
  c.options.particles = particles;
  c.options.threads = threads;
  c.options.seed = seed;
  return c;
}

RunResult run(const SlamConfig& config, const std::string& world = "small_room", uint64_t sim_seed = 1,
              const OnIntegration& on = nullptr, const std::string& circuit = "back_and_forth") {
  wheelchair_sim::SimulationSetup::Options so;
  so.world = world;
  so.circuit = circuit;
  so.noise = "thesis";
  so.seed = sim_seed;
  wheelchair_sim::SimulationSetup setup(so);
  ParticleFilterSlam slam;
  slam.configure(config);
  Feeder feeder(slam, on);
  wheelchair_sim::CircuitRunner::run(setup.simulation(), *setup.circuit(), &feeder);
  RunResult r;
  r.trajectory = slam.trajectory();
  r.integrated_stamps = feeder.stamps;
  // Odometry, and so the SLAM map frame, starts at zero at the start pose.
  const Pose2D start_inverse = setup.start().inverse();
  for (const auto& o : feeder.online) r.online.push_back({o.first, start_inverse * o.second});
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& p : r.trajectory) {
    const auto it = feeder.truth.find(p.stamp);
    if (it == feeder.truth.end()) continue;
    const Pose2D truth = start_inverse * it->second;
    const double e = std::hypot(p.pose.x - truth.x, p.pose.y - truth.y);
    sum += e;
    ++n;
    r.ate_max = std::max(r.ate_max, e);
    r.heading_max = std::max(r.heading_max, std::fabs(wheelchair_hw::normalizeAngle(p.pose.theta - truth.theta)));
  }
  r.ate_mean = n ? sum / n : 1e9;
  const Pose2D truth = start_inverse * setup.simulation().groundTruth();
  const Pose2D& odom = setup.simulation().odometry();
  r.odometry_error = std::hypot(truth.x - odom.x, truth.y - odom.y);
  r.map = slam.map();
  r.cost = slam.cost();
  r.stats = slam.stats();
  return r;
}

// A drive like the explorer's: a full turn on the spot (0.3 rad/s), then
// straight legs (0.4 m/s) and quarter turns. Returns the circuit file.
std::string explorerDrive() {
  const std::string file = testing::TempDir() + "/pf_explorer_drive.yaml";
  std::ofstream(file) << "type: cmd_vel_replay\nhold_last: 1.0\ncommands:\n"
                         "  - [0.0, 0.0, 0.3]\n  - [21.0, 0.4, 0.0]\n  - [31.0, 0.0, 0.3]\n"
                         "  - [36.2, 0.4, 0.0]\n  - [42.2, 0.0, -0.3]\n  - [47.4, 0.4, 0.0]\n"
                         "  - [55.4, 0.0, 0.0]\n";
  return file;
}

}  // namespace

TEST(ParticleFilterSlam, IsRegisteredAndReadsItsOptions) {
  auto b = BackendRegistry::create("particle_filter");
  EXPECT_EQ(b->name(), "particle_filter");
  SlamConfig c = pfConfig();
  c.params["resample_treshold"] = 0.5;
  try {
    b->configure(c);
    FAIL() << "expected a ConfigError";
  } catch (const wheelchair_hw::ConfigError& e) {
    EXPECT_EQ(e.key(), "particle_filter.resample_treshold");
  }
  SlamConfig bad = pfConfig();
  bad.params["resample_threshold"] = 1.5;
  try {
    b->configure(bad);
    FAIL() << "expected a ConfigError";
  } catch (const wheelchair_hw::ConfigError& e) {
    EXPECT_EQ(e.key(), "particle_filter.resample_threshold");
  }
  SlamConfig good = pfConfig();
  good.params["likelihood_beams"] = 12.5;
  good.params["sigma_xy_per_m"] = 0.2;
  good.params["map_export"] = "probability";
  ParticleFilterSlam s;
  s.configure(good);
  EXPECT_DOUBLE_EQ(s.backendOptions().likelihood_beams, 12.5);
  EXPECT_DOUBLE_EQ(s.backendOptions().sigma_xy_per_m, 0.2);
  EXPECT_EQ(s.backendOptions().map_export, "probability");
  // Defaults as documented.
  const ParticleFilterSlam::Options d;
  EXPECT_DOUBLE_EQ(d.resample_threshold, 0.5);
  EXPECT_EQ(SlamOptions().particles, 30);
}

TEST(ParticleFilterSlam, MapsTheSmallRoomWhereOdometryDrifts) {
  const RunResult r = run(pfConfig());
  // The thesis odometry (75 % scale error plus noise) is metres off by the end.
  EXPECT_GT(r.odometry_error, 1.0);
  EXPECT_LT(r.ate_mean, 0.08) << "max " << r.ate_max;
  EXPECT_LT(r.ate_max, 0.25);
  EXPECT_LT(r.heading_max, 0.1);
  EXPECT_GT(r.cost.integrations, 20u);
  EXPECT_GT(r.cost.memory_bytes, 0u);
  EXPECT_LT(r.stats.refused, r.stats.matches / 20 + 1);
  EXPECT_GT(r.map.width(), 0);
  std::cout << "small_room, 30 particles: ATE mean " << r.ate_mean << " m, max " << r.ate_max << " m, heading max "
            << r.heading_max << " rad; odometry end error " << r.odometry_error << " m; " << r.cost.integrations
            << " integrations, " << r.stats.resamplings << " resamplings, " << r.cost.total_s << " s, "
            << r.cost.memory_bytes / 1e6 << " MB\n";
}

// Issue 6: how the explorer drives (a full turn on the spot, then straight
// legs and quarter turns) under the thesis odometry, whose 25 % scale error
// puts the odometry prediction about 0.17 m / 0.08 rad off at every
// integration, outside the matcher's basin. The particles' matches must
// still land (from the tracked increment), so that the reported pose, the
// best particle's, stays on the truth instead of jumping between the modes
// of particles scattered by failed matches.
TEST(ParticleFilterSlam, ReportedPoseFollowsTurnsOnTheSpotDespiteTheOdometryScaleError) {
  const RunResult r = run(pfConfig(), "small_room", 1, nullptr, explorerDrive());
  ASSERT_GT(r.online.size(), 30u);
  EXPECT_GT(r.odometry_error, 0.5);
  double worst = 0.0, worst_heading = 0.0, worst_jump = 0.0;
  for (std::size_t k = 0; k < r.online.size(); ++k) {
    const Pose2D& p = r.online[k].first;
    const Pose2D& t = r.online[k].second;
    worst = std::max(worst, std::hypot(p.x - t.x, p.y - t.y));
    worst_heading = std::max(worst_heading, std::fabs(wheelchair_hw::normalizeAngle(p.theta - t.theta)));
    if (k == 0) continue;
    // The reported motion between integrations against the true one: a
    // switch to a particle in another mode shows as a jump.
    const Pose2D reported = r.online[k - 1].first.between(p), truly = r.online[k - 1].second.between(t);
    worst_jump = std::max(worst_jump, std::hypot(reported.x - truly.x, reported.y - truly.y));
  }
  std::cout << "explorer-like drive: reported pose error max " << worst << " m, heading " << worst_heading
            << " rad, jump max " << worst_jump << " m over " << r.online.size() << " integrations; odometry end error "
            << r.odometry_error << " m\n";
  EXPECT_LT(worst, 0.15);
  EXPECT_LT(worst_heading, 0.05);
  EXPECT_LT(worst_jump, 0.1);
}

TEST(ParticleFilterSlam, TrajectoryIsTheBestParticlesPath) {
  std::vector<std::vector<Pose2D>> best_paths;
  std::vector<double> stamps;
  const RunResult r = run(pfConfig(10), "small_room", 3, [&](const ParticleFilterSlam& s, double stamp) {
    stamps.push_back(stamp);
    best_paths.push_back(s.particles()[s.bestIndex()].path.poses());
    // The online pose is the best particle's.
    const Pose2D& best = s.particles()[s.bestIndex()].pose;
    EXPECT_EQ(s.pose().x, best.x);
    EXPECT_EQ(s.pose().y, best.y);
    EXPECT_EQ(s.pose().theta, best.theta);
  });
  ASSERT_FALSE(best_paths.empty());
  const std::vector<Pose2D>& path = best_paths.back();
  ASSERT_EQ(path.size(), stamps.size());
  std::map<double, Pose2D> revised;
  for (const auto& p : r.trajectory) revised[p.stamp] = p.pose;
  for (std::size_t k = 0; k < stamps.size(); ++k) {
    const Pose2D& p = revised.at(stamps[k]);
    EXPECT_NEAR(p.x, path[k].x, 1e-9) << k;
    EXPECT_NEAR(p.y, path[k].y, 1e-9) << k;
    EXPECT_NEAR(wheelchair_hw::normalizeAngle(p.theta - path[k].theta), 0.0, 1e-9) << k;
  }
}

TEST(ParticleFilterSlam, ResultDoesNotDependOnTheThreadCount) {
  const RunResult one = run(pfConfig(12, 1, 5), "small_room", 2);
  const RunResult two = run(pfConfig(12, 2, 5), "small_room", 2);
  const RunResult three = run(pfConfig(12, 3, 5), "small_room", 2);
  ASSERT_EQ(one.trajectory.size(), two.trajectory.size());
  ASSERT_EQ(one.trajectory.size(), three.trajectory.size());
  for (std::size_t i = 0; i < one.trajectory.size(); ++i) {
    ASSERT_EQ(one.trajectory[i].pose.x, two.trajectory[i].pose.x) << i;
    ASSERT_EQ(one.trajectory[i].pose.y, two.trajectory[i].pose.y) << i;
    ASSERT_EQ(one.trajectory[i].pose.theta, two.trajectory[i].pose.theta) << i;
    ASSERT_EQ(one.trajectory[i].pose.x, three.trajectory[i].pose.x) << i;
    ASSERT_EQ(one.trajectory[i].pose.theta, three.trajectory[i].pose.theta) << i;
  }
  EXPECT_EQ(one.map.cells(), two.map.cells());
  EXPECT_EQ(one.stats.resamplings, two.stats.resamplings);
  // Another seed is another run.
  const RunResult other = run(pfConfig(12, 1, 6), "small_room", 2);
  bool differs = other.trajectory.size() != one.trajectory.size();
  for (std::size_t i = 0; !differs && i < one.trajectory.size(); ++i) {
    differs = one.trajectory[i].pose.x != other.trajectory[i].pose.x;
  }
  EXPECT_TRUE(differs);
}

TEST(ParticleFilterSlam, ResamplesOnlyWhenNeffFallsBelowTheThreshold) {
  for (double threshold : {0.0, 0.5, 1.0}) {
    SlamConfig c = pfConfig(20);
    c.params["resample_threshold"] = threshold;
    // Weights peaked enough for Neff to fall now and then: the particles'
    // matches agree to millimetres here, and at the default weighting Neff
    // stays above 19.9 of 20.
    c.params["likelihood_beams"] = 100.0;
    int updates = 0, resampled = 0, below = 0;
    run(c, "small_room", 1, [&](const ParticleFilterSlam& s, double) {
      const ParticleFilterSlam::UpdateInfo& u = s.lastUpdate();
      if (u.update <= 1) return;  // the first scan starts the filter
      ++updates;
      const bool is_below = u.neff < threshold * 20.0;
      below += is_below ? 1 : 0;
      EXPECT_EQ(u.resampled, is_below) << "threshold " << threshold << ", Neff " << u.neff;
      resampled += u.resampled ? 1 : 0;
      EXPECT_GE(u.neff, 1.0 - 1e-9);
      EXPECT_LE(u.neff, 20.0 + 1e-9);
      // Without resampling every particle inserts into its own map.
      if (!u.resampled) {
        EXPECT_EQ(u.inserted, 20u);
      }
    });
    ASSERT_GT(updates, 20);
    if (threshold == 0.0) {
      EXPECT_EQ(resampled, 0);
    } else {
      EXPECT_EQ(resampled, below);
    }
    if (threshold == 0.5) {
      // Selective: some updates resample, some do not.
      EXPECT_GT(resampled, 0);
      EXPECT_LT(resampled, updates);
    }
    std::cout << "resample_threshold " << threshold << ": " << resampled << " of " << updates
              << " updates resampled\n";
  }
}

TEST(ParticleFilterSlam, ResampledCopiesShareTheirMapsTiles) {
  SlamConfig c = pfConfig(20);
  c.params["resample_threshold"] = 1.0;  // resample at every update
  int checked = 0;
  run(c, "small_room", 1, [&](const ParticleFilterSlam& s, double) {
    const ParticleFilterSlam::UpdateInfo& u = s.lastUpdate();
    if (!u.resampled) return;
    const std::vector<Particle>& ps = s.particles();
    // Copies of one parent inserted once: fewer inserts than particles, and
    // particles with the same head of path share every tile of their map.
    EXPECT_LE(u.inserted, ps.size());
    std::size_t copies = 0;
    for (std::size_t i = 1; i < ps.size(); ++i) {
      if (!ps[i].path.sameHead(ps[i - 1].path)) continue;
      ++copies;
      const TileGrid<float>& a = ps[i].map.occupancy().grid();
      const TileGrid<float>& b = ps[i - 1].map.occupancy().grid();
      ASSERT_EQ(a.tileCount(), b.tileCount());
      ASSERT_EQ(a.sharedTileCount(), a.tileCount());
      a.forEachTile([&](int tx, int ty, const float*) { ASSERT_TRUE(a.sharesTileWith(b, tx, ty)); });
      ASSERT_TRUE(ps[i].map.field().distances().sharedTileCount() == ps[i].map.field().distances().tileCount());
    }
    EXPECT_EQ(copies, ps.size() - u.inserted);
    ++checked;
  });
  EXPECT_GT(checked, 10);
}

TEST(ParticleFilterSlam, DistinctParticlesShareTheTilesNoScanChanged) {
  SlamConfig c = pfConfig(20);
  c.params["resample_threshold"] = 0.0;  // never resample: 20 lineages from one start
  std::size_t shared = 0, tiles = 0;
  std::size_t memory_all = 0, memory_one = 0;
  run(c, "small_room", 1, [&](const ParticleFilterSlam& s, double) {
    if (s.lastUpdate().update != 8) return;
    for (const Particle& p : s.particles()) {
      shared += p.map.occupancy().grid().sharedTileCount();
      tiles += p.map.occupancy().grid().tileCount();
      memory_all += p.map.memoryBytes();
    }
    memory_one = s.particles()[0].map.occupancy().grid().tileCount() * sizeof(TileGrid<float>::Tile);
  }, explorerDrive());
  ASSERT_GT(tiles, 0u);
  // Eight scans turning on the spot rewrite most tiles but not the ones the
  // front LiDAR has not faced yet (unsaturated cells of a shared tile are
  // written only where a scan reaches).
  EXPECT_GT(shared, 0u);
  EXPECT_GT(memory_one, 0u);
  EXPECT_LT(memory_all, 20 * 3 * memory_one);  // three grids per map, shared tiles counted once
  std::cout << "after 8 updates without resampling: " << shared << " of " << tiles << " tiles shared\n";
}

TEST(ParticleFilterSlam, OneParticleWorks) {
  const RunResult r = run(pfConfig(1));
  std::cout << "one particle: ATE mean " << r.ate_mean << " m, max " << r.ate_max << " m, " << r.stats.refused
            << " of " << r.stats.matches << " matches refused\n";
  EXPECT_LT(r.ate_mean, 0.1);
  EXPECT_EQ(r.stats.resamplings, 0u);  // Neff is always 1 = N
}
