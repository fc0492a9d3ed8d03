// The MRPT wrappers (mrpt_icp, mrpt_rbpf): conversions, configuration, and
// tracking on simulated runs with known ground truth.
#include <gtest/gtest.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimplePointsMap.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "slam_plugins/backend_registry.h"
#include "slam_plugins/mrpt_backends.h"
#include "slam_plugins/mrpt_conversions.h"
#include "slam_plugins/mrpt_icp_slam.h"
#include "slam_plugins/mrpt_rbpf_slam.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/test_scratch_dir.h"
#include "wheelchair_sim/circuit_runner.h"
#include "wheelchair_sim/simulation_setup.h"

using namespace slam_plugins;
using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;

namespace {

// A group as SlamBackendBase builds it: beams from `origin` (in base_link),
// bearing angle_min + i * increment in the sensor frame, `range(i)` < 0 for a
// dropped beam, > max_range for no return.
template <typename Range>
PointCloud::Group makeGroup(const Pose2D& origin, double angle_min, double increment, int beams, double max_range,
                            Range range) {
  PointCloud::Group g;
  g.origin = origin;
  for (int i = 0; i < beams; ++i) {
    const double r = range(i);
    if (r < 0.0) continue;
    const double a = angle_min + i * increment;
    const double rr = std::min(r, max_range);
    double x, y;
    origin.transformPoint(rr * std::cos(a), rr * std::sin(a), x, y);
    (r >= max_range ? g.misses : g.hits).push_back({x, y});
  }
  return g;
}

// Largest distance from a point of `points` (MRPT's) to the nearest of `hits`, and the count.
double worstMatch(const mrpt::maps::CSimplePointsMap& points, const std::vector<Point2D>& hits) {
  double worst = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    float px, py, pz;
    points.getPoint(i, px, py, pz);
    double best = 1e9;
    for (const Point2D& h : hits) best = std::min(best, std::hypot(px - h.x, py - h.y));
    worst = std::max(worst, best);
  }
  return worst;
}

struct RunResult {
  double ate_mean = 0.0;        // m, revised trajectory at the scan stamps
  double ate_max = 0.0;
  double online_ate_mean = 0.0; // m, the online poses
  double keyframe_ate_mean = 0.0;  // m, revised poses at the integrated scans
  double heading_max = 0.0;     // rad
  double odometry_error = 0.0;  // m, position error of odometry at the end
  std::size_t scans = 0;        // scans fed
  std::vector<wheelchair_hw::StampedPose> trajectory;
  OccupancyGrid map;
  std::shared_ptr<const wheelchair_sim::World> world;
  Pose2D start;
  CostSummary cost;
  std::string console;  // what the run printed
};

class Feeder : public wheelchair_sim::CircuitRunner::Listener {
 public:
  Feeder(SlamBackend& slam, const Pose2D& odometry_origin) : slam_(slam), origin_(odometry_origin) {}
  void onScan(const wheelchair_sim::Simulation& sim, const wheelchair_hw::Scan& scan) override {
    if (slam_.addScan(scan, origin_ * sim.odometry())) integrated.push_back(scan.stamp);
    truth[scan.stamp] = sim.groundTruth();
    online[scan.stamp] = slam_.pose();
    ++scans;
  }
  std::map<double, Pose2D> truth, online;
  std::vector<double> integrated;
  std::size_t scans = 0;

 private:
  SlamBackend& slam_;
  Pose2D origin_;
};

// `odometry_origin`: where the odometry frame's origin sits in the frame it
// reports in (a chair whose odometry does not start at zero).
RunResult run(SlamBackend& slam, const SlamConfig& config, uint64_t seed = 1, const std::string& sensors = "",
              const Pose2D& odometry_origin = Pose2D()) {
  wheelchair_sim::SimulationSetup::Options so;
  so.sensors = sensors;
  so.world = "small_room";
  so.circuit = "back_and_forth";
  so.noise = "thesis";
  so.seed = seed;
  wheelchair_sim::SimulationSetup setup(so);
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  slam.configure(config);
  Feeder feeder(slam, odometry_origin);
  wheelchair_sim::CircuitRunner::run(setup.simulation(), *setup.circuit(), &feeder);
  RunResult r;
  r.trajectory = slam.trajectory();
  r.map = slam.map();
  r.console = ::testing::internal::GetCapturedStdout();
  r.console += ::testing::internal::GetCapturedStderr();
  // Odometry, and so the SLAM map frame, starts at zero at the start pose.
  const Pose2D start_inverse = odometry_origin * setup.start().inverse();
  for (auto& t : feeder.truth) t.second = start_inverse * t.second;
  r.start = start_inverse.inverse();
  r.scans = feeder.scans;
  double sum = 0.0, online_sum = 0.0, keyframe_sum = 0.0;
  std::size_t n = 0, keyframes = 0;
  for (const auto& p : r.trajectory) {
    const auto it = feeder.truth.find(p.stamp);
    if (it == feeder.truth.end()) continue;
    const double e = std::hypot(p.pose.x - it->second.x, p.pose.y - it->second.y);
    const Pose2D& o = feeder.online[p.stamp];
    online_sum += std::hypot(o.x - it->second.x, o.y - it->second.y);
    sum += e;
    ++n;
    if (std::binary_search(feeder.integrated.begin(), feeder.integrated.end(), p.stamp)) {
      keyframe_sum += e;
      ++keyframes;
    }
    r.ate_max = std::max(r.ate_max, e);
    r.heading_max = std::max(r.heading_max, std::fabs(wheelchair_hw::normalizeAngle(p.pose.theta - it->second.theta)));
  }
  r.ate_mean = n ? sum / n : 1e9;
  r.online_ate_mean = n ? online_sum / n : 1e9;
  r.keyframe_ate_mean = keyframes ? keyframe_sum / keyframes : 1e9;
  const Pose2D truth = start_inverse * setup.simulation().groundTruth();
  const Pose2D odom = odometry_origin * setup.simulation().odometry();
  r.odometry_error = std::hypot(truth.x - odom.x, truth.y - odom.y);
  r.world = setup.world();
  r.cost = slam.cost();
  return r;
}

SlamConfig config(const std::string& plugin) {
  SlamConfig c;
  c.plugin = plugin;
  return c;
}

// Share of the reference map's walls (that the SLAM map saw) which the SLAM
// map has occupied within `tolerance` m; `start` is the world pose of the SLAM map frame.
double wallRecall(const OccupancyGrid& slam_map, const OccupancyGrid& reference, const Pose2D& start, double tolerance) {
  const Pose2D to_map = start.inverse();
  std::size_t walls = 0, found = 0;
  const int reach = static_cast<int>(std::ceil(tolerance / slam_map.resolution()));
  for (int cy = 0; cy < reference.height(); ++cy) {
    for (int cx = 0; cx < reference.width(); ++cx) {
      if (reference.at(cx, cy) != OccupancyGrid::kOccupied) continue;
      int sx, sy;
      double mx, my;
      to_map.transformPoint(reference.centreX(cx), reference.centreY(cy), mx, my);
      if (!slam_map.cellOf(mx, my, sx, sy)) continue;
      bool seen = false, hit = false;
      for (int dy = -reach; dy <= reach; ++dy) {
        for (int dx = -reach; dx <= reach; ++dx) {
          if (!slam_map.inside(sx + dx, sy + dy)) continue;
          const int8_t v = slam_map.at(sx + dx, sy + dy);
          seen = seen || v != OccupancyGrid::kUnknown;
          hit = hit || v > 50;
        }
      }
      if (!seen) continue;
      ++walls;
      found += hit ? 1 : 0;
    }
  }
  return walls ? static_cast<double>(found) / walls : 0.0;
}

template <typename Backend>
void expectConfigError(SlamConfig c, const std::string& key) {
  Backend b;
  try {
    b.configure(c);
    FAIL() << "expected a ConfigError about " << key;
  } catch (const wheelchair_hw::ConfigError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

// A scan from `pose` (in the room frame) inside the box [-5, 5] x [-3, 3].
wheelchair_hw::Scan boxScan(const Pose2D& pose, double stamp) {
  wheelchair_hw::Scan scan;
  scan.stamp = stamp;
  scan.mount.fov = M_PI;
  scan.mount.beams = 181;
  scan.angle_min = -0.5 * M_PI;
  scan.angle_increment = M_PI / 180.0;
  for (int i = 0; i < 181; ++i) {
    const double a = pose.theta + scan.angle_min + i * scan.angle_increment;
    const double c = std::cos(a), s = std::sin(a);
    double t = 1e9;
    if (c > 1e-9) t = std::min(t, (5.0 - pose.x) / c);
    if (c < -1e-9) t = std::min(t, (-5.0 - pose.x) / c);
    if (s > 1e-9) t = std::min(t, (3.0 - pose.y) / s);
    if (s < -1e-9) t = std::min(t, (-3.0 - pose.y) / s);
    scan.ranges.push_back(static_cast<float>(t));
  }
  return scan;
}

}  // namespace

TEST(MrptBackends, MrptPrintsOnlyWhenVerbose) {
  for (const bool verbose : {false, true}) {
    SlamConfig c = config("mrpt_icp");
    c.params["verbose"] = verbose;
    MrptIcpSlam slam;
    ::testing::internal::CaptureStdout();
    ::testing::internal::CaptureStderr();
    slam.configure(c);
    for (int k = 0; k < 5; ++k) {
      const Pose2D p(-2.0 + 0.6 * k, 0.1 * k, 0.05 * k);
      slam.addScan(boxScan(p, k), p);
    }
    const std::string console = ::testing::internal::GetCapturedStdout() + ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(slam.cost().integrations, 5u);
    EXPECT_NEAR(slam.pose().x, 0.4, 0.05);
    if (verbose) {
      EXPECT_NE(console, "");
    } else {
      EXPECT_EQ(console, "");
    }
  }
}

TEST(MrptConversions, RangeScanKeepsEveryReturnWhereItWas) {
  // A 270 deg LiDAR, mounted rotated and off-centre, with dropped beams and beams without return.
  const Pose2D origin(0.4, -0.2, 2.5);
  const double inc = M_PI / 720.0;
  const PointCloud::Group g = makeGroup(origin, -0.75 * M_PI, inc, 1081, 18.0, [](int i) {
    if (i % 17 == 3) return -1.0;   // NaN: dropped
    if (i % 29 == 5) return 100.0;  // no return
    return 2.0 + 0.5 * std::sin(0.01 * i);
  });
  const auto scan = MrptConversions::toRangeScan(g, 18.0, 0.01, 12.5, "front");
  ASSERT_TRUE(scan);
  EXPECT_EQ(scan->getScanSize(), 1081u);
  EXPECT_NEAR(scan->aperture, 1080 * inc, 1e-5);
  EXPECT_EQ(scan->sensorLabel, "front");
  EXPECT_NEAR(mrpt::Clock::toDouble(scan->timestamp), 12.5, 1e-6);
  std::size_t valid = 0;
  for (std::size_t i = 0; i < scan->getScanSize(); ++i) valid += scan->getScanRangeValidity(i) ? 1 : 0;
  EXPECT_EQ(valid, g.hits.size());
  mrpt::maps::CSimplePointsMap points;
  points.insertionOptions.minDistBetweenLaserPoints = 0.0f;
  points.insertObservation(*scan);
  EXPECT_EQ(points.size(), g.hits.size());
  EXPECT_LT(worstMatch(points, g.hits), 1e-4);
}

TEST(MrptConversions, FullCircleScanIsNotCutInsideItsData) {
  const Pose2D origin(-0.1, 0.0, -1.0);
  const PointCloud::Group g = makeGroup(origin, -M_PI + 0.3, 2.0 * M_PI / 360.0, 360, 18.0,
                                        [](int i) { return i == 0 || i == 359 || i == 200 ? 100.0 : 3.0; });
  const auto scan = MrptConversions::toRangeScan(g, 18.0, 0.01, 0.0, "l");
  ASSERT_TRUE(scan);
  EXPECT_EQ(scan->getScanSize(), 360u);
  mrpt::maps::CSimplePointsMap points;
  points.insertionOptions.minDistBetweenLaserPoints = 0.0f;
  points.insertObservation(*scan);
  EXPECT_EQ(points.size(), 357u);
  EXPECT_LT(worstMatch(points, g.hits), 1e-4);
  // One observation per group, labelled in order; an empty group gives none.
  PointCloud cloud;
  cloud.groups = {g, PointCloud::Group(), g};
  const mrpt::obs::CSensoryFrame sf = MrptConversions::toSensoryFrame(cloud, 18.0, 0.01);
  ASSERT_EQ(sf.size(), 2u);
  EXPECT_EQ(sf.getObservationByIndex(1)->sensorLabel, "lidar2");
}

TEST(MrptConversions, GridCellsBecomeOccupancyWithUnknownKept) {
  mrpt::maps::COccupancyGridMap2D grid(-5.0f, 5.0f, -5.0f, 5.0f, 0.05f);
  // A wall 3 m ahead of a sensor at (1, 1) looking along +y.
  const Pose2D origin(1.0, 1.0, M_PI / 2);
  const PointCloud::Group g = makeGroup(origin, -0.3, 0.01, 61, 18.0, [](int i) {
    return 3.0 / std::cos(-0.3 + 0.01 * i);
  });
  const auto scan = MrptConversions::toRangeScan(g, 18.0, 0.01, 0.0, "l");
  for (int k = 0; k < 3; ++k) grid.insertObservation(*scan);
  const OccupancyGrid out = MrptConversions::toOccupancyGrid(grid);
  EXPECT_NEAR(out.resolution(), 0.05, 1e-6);
  int cx, cy;
  ASSERT_TRUE(out.cellOf(1.0, 4.01, cx, cy));
  EXPECT_GT(out.at(cx, cy), 65);  // the wall
  ASSERT_TRUE(out.cellOf(1.0, 2.5, cx, cy));
  EXPECT_GE(out.at(cx, cy), 0);  // seen free
  EXPECT_LT(out.at(cx, cy), 35);
  ASSERT_TRUE(out.cellOf(-4.0, -4.0, cx, cy));
  EXPECT_EQ(out.at(cx, cy), OccupancyGrid::kUnknown);
  const OccupancyGrid trinary = MrptConversions::toOccupancyGrid(grid, MrptConversions::Export::kTrinary);
  ASSERT_TRUE(trinary.cellOf(1.0, 4.01, cx, cy));
  EXPECT_EQ(trinary.at(cx, cy), OccupancyGrid::kOccupied);
  ASSERT_TRUE(trinary.cellOf(1.0, 2.5, cx, cy));
  EXPECT_EQ(trinary.at(cx, cy), OccupancyGrid::kFree);
}

TEST(MrptBackends, ConfigErrorsNameTheKey) {
  SlamConfig c = config("mrpt_icp");
  c.params["icp_treshold_dist"] = 0.3;
  expectConfigError<MrptIcpSlam>(c, "mrpt_icp.icp_treshold_dist");
  c = config("mrpt_icp");
  c.params["min_goodness"] = 1.5;
  expectConfigError<MrptIcpSlam>(c, "mrpt_icp.min_goodness");
  c = config("mrpt_icp");
  c.options.use_odometry = false;
  expectConfigError<MrptIcpSlam>(c, "use_odometry");

  c = config("mrpt_rbpf");
  c.params["proposal"] = "gmapping";
  expectConfigError<MrptRbpfSlam>(c, "mrpt_rbpf.proposal");
  c = config("mrpt_rbpf");
  c.params["icp_alfa"] = 1.0;
  expectConfigError<MrptRbpfSlam>(c, "mrpt_rbpf.icp_alfa");
  c = config("mrpt_rbpf");
  c.params["particels"] = 10;
  expectConfigError<MrptRbpfSlam>(c, "mrpt_rbpf.particels");
  c = config("mrpt_rbpf");
  c.params["map_insertion_angle"] = 0.0;  // with the distance's default of 2 m
  expectConfigError<MrptRbpfSlam>(c, "mrpt_rbpf.map_insertion_angle");
  c = config("mrpt_rbpf");
  c.params["point_spacing"] = -0.01;
  expectConfigError<MrptRbpfSlam>(c, "mrpt_rbpf.point_spacing");
  c = config("mrpt_rbpf");
  c.params["map_insertion_angle"] = -0.5;
  expectConfigError<MrptRbpfSlam>(c, "mrpt_rbpf.map_insertion_angle");
  c = config("mrpt_rbpf");
  c.params["icp_map"] = "grid";  // MRPT's LM ICP (the default) cannot align to a grid
  expectConfigError<MrptRbpfSlam>(c, "mrpt_rbpf.icp_algorithm");

  c = config("mrpt_rbpf");
  c.params["proposal"] = "optimal";
  c.params["lf_sigma"] = 0.1;
  c.params["verbose"] = true;
  MrptRbpfSlam rbpf;
  rbpf.configure(c);
  EXPECT_EQ(rbpf.backendOptions().proposal, "optimal");
  EXPECT_DOUBLE_EQ(rbpf.backendOptions().lf_sigma, 0.1);
  EXPECT_TRUE(rbpf.backendOptions().verbose);
}

TEST(MrptBackends, NamesAreValidConfigAndTheRegistryCreatesThemOnceRegistered) {
  const SlamConfig c = SlamConfig::parse(
      YAML::Load("plugin: mrpt_icp\nmrpt_icp: {min_goodness: 0.5}\nmrpt_rbpf: {proposal: optimal}\n"), "slam.yaml");
  EXPECT_EQ(c.plugin, "mrpt_icp");
  MrptIcpSlam icp;
  icp.configure(c);
  EXPECT_DOUBLE_EQ(icp.backendOptions().min_goodness, 0.5);
  // slam_core knows the names but not the classes until slam_mrpt registers them.
  EXPECT_THROW(BackendRegistry::create("mrpt_rbpf"), std::invalid_argument);
  MrptBackends::registerAll();
  MrptBackends::registerAll();
  const auto names = BackendRegistry::names();
  EXPECT_EQ(std::count(names.begin(), names.end(), "mrpt_icp"), 1);
  EXPECT_EQ(std::count(names.begin(), names.end(), "mrpt_rbpf"), 1);
  EXPECT_EQ(BackendRegistry::create("mrpt_icp")->name(), "mrpt_icp");
  EXPECT_EQ(BackendRegistry::create("mrpt_rbpf")->name(), "mrpt_rbpf");
}

TEST(MrptIcpSlam, TracksTheSmallRoomCircuitWhereOdometryDrifts) {
  MrptIcpSlam slam;
  const RunResult r = run(slam, config("mrpt_icp"));
  EXPECT_GT(r.odometry_error, 1.0);
  EXPECT_LT(r.ate_mean, 0.15) << "max " << r.ate_max;
  EXPECT_LT(r.ate_max, 0.4);
  EXPECT_LT(r.heading_max, 0.15);
  EXPECT_GT(r.cost.integrations, 20u);
  // MRPT processed every integration the motion gate chose.
  EXPECT_EQ(slam.stats().processed, r.cost.integrations);
  EXPECT_GT(slam.stats().inserted, r.cost.integrations * 9 / 10);
  EXPECT_GT(r.cost.memory_bytes, 0u);
  EXPECT_EQ(r.trajectory.size(), r.scans);
  EXPECT_GT(wallRecall(r.map, r.world->referenceMap(), r.start, 0.15), 0.8);
  EXPECT_EQ(r.console, "") << "MRPT printed although verbose is false";
  EXPECT_LT(r.keyframe_ate_mean, 0.1);
  std::cout << "mrpt_icp small_room: ATE mean " << r.ate_mean << " m (at integrations " << r.keyframe_ate_mean
            << "), max " << r.ate_max << " m, heading max "
            << r.heading_max << " rad; odometry end error " << r.odometry_error << " m; " << r.cost.integrations
            << " integrations, " << slam.stats().inserted << " inserted; " << r.cost.scans << " scans in "
            << r.cost.total_s << " s\n";
}

TEST(MrptIcpSlam, TracksWithTwoLidarsFacingOppositeWays) {
  // One observation per LiDAR, each from its own mount pose.
  const std::string sensors = wheelchair_hw::testing::scratchRoot() + "/two_lidars.yaml";
  std::ofstream(sensors) << "sensors:\n"
                            "  - {name: front, x: 0.545, y: 0.0, yaw_deg: 0, fov_deg: 180, beams: 360}\n"
                            "  - {name: back, x: -0.345, y: 0.0, yaw_deg: 180, fov_deg: 180, beams: 360}\n";
  MrptIcpSlam slam;
  const RunResult r = run(slam, config("mrpt_icp"), 1, sensors);
  EXPECT_LT(r.keyframe_ate_mean, 0.1);
  EXPECT_LT(r.ate_mean, 0.15) << "max " << r.ate_max;
  EXPECT_LT(r.heading_max, 0.15);
  EXPECT_EQ(slam.stats().processed, r.cost.integrations);
  // Both LiDARs' scans went into the map (nearly) every time.
  EXPECT_GT(slam.stats().inserted, r.cost.integrations * 18 / 10);
  EXPECT_GT(wallRecall(r.map, r.world->referenceMap(), r.start, 0.15), 0.8);
  std::cout << "mrpt_icp small_room, two LiDARs: ATE mean " << r.ate_mean << " m (at integrations "
            << r.keyframe_ate_mean << "), max " << r.ate_max << " m; " << r.cost.integrations << " integrations, "
            << slam.stats().inserted << " observations inserted\n";
}

TEST(MrptRbpfSlam, TracksTheSmallRoomCircuitWithOnePosePerScan) {
  MrptRbpfSlam slam;
  SlamConfig c = config("mrpt_rbpf");
  c.options.particles = 10;
  const RunResult r = run(slam, c);
  EXPECT_GT(r.odometry_error, 1.0);
  EXPECT_LT(r.ate_mean, 0.15) << "max " << r.ate_max;
  EXPECT_LT(r.ate_max, 0.4);
  EXPECT_LT(r.online_ate_mean, 0.2);
  EXPECT_LT(r.heading_max, 0.15);
  EXPECT_GT(r.cost.integrations, 20u);
  EXPECT_EQ(slam.stats().steps, r.cost.integrations);
  // The maps are updated every 2 m or 30 deg, the filter steps at every integration.
  EXPECT_GT(slam.stats().map_updates, 5u);
  EXPECT_LT(slam.stats().map_updates, r.cost.integrations * 3 / 4);
  // The revised trajectory: one pose per scan, hung off the best particle's path.
  EXPECT_EQ(r.trajectory.size(), r.scans);
  EXPECT_EQ(slam.particles().size(), 10u);
  double weights = 0.0;
  for (const auto& p : slam.particles()) weights += p.second;
  EXPECT_NEAR(weights, 1.0, 1e-9);
  EXPECT_GT(r.cost.memory_bytes, 0u);
  EXPECT_GT(wallRecall(r.map, r.world->referenceMap(), r.start, 0.15), 0.8);
  EXPECT_EQ(r.console, "") << "MRPT printed although verbose is false";
  EXPECT_LT(r.keyframe_ate_mean, 0.1);
  std::cout << "mrpt_rbpf small_room (10 particles): ATE mean " << r.ate_mean << " m (online " << r.online_ate_mean
            << ", at integrations " << r.keyframe_ate_mean << "), max " << r.ate_max << " m, heading max " << r.heading_max << " rad; odometry end error "
            << r.odometry_error << " m; " << r.cost.integrations << " integrations; " << r.cost.scans << " scans in "
            << r.cost.total_s << " s\n";
}

// The wrapper's first settings: ICP against each particle's grid, and a map
// update at every integration (map_insertion_* 0, MRPT's own distances bypassed).
TEST(MrptRbpfSlam, GridIcpWithAMapUpdateAtEveryIntegrationTracksTheSmallRoom) {
  MrptRbpfSlam slam;
  SlamConfig c = config("mrpt_rbpf");
  c.options.particles = 10;
  c.params["icp_map"] = "grid";
  c.params["icp_algorithm"] = "classic";
  c.params["icp_threshold_dist"] = 0.3;
  c.params["icp_threshold_ang"] = 0.0;
  c.params["icp_max_iterations"] = 80;
  c.params["icp_alfa"] = 0.8;
  c.params["icp_smallest_threshold_dist"] = 0.05;
  c.params["icp_min_quality"] = 0.7;
  c.params["resampling"] = "systematic";
  c.params["map_insertion_distance"] = 0.0;
  c.params["map_insertion_angle"] = 0.0;
  const RunResult r = run(slam, c);
  EXPECT_EQ(slam.stats().steps, r.cost.integrations);
  EXPECT_EQ(slam.stats().map_updates, r.cost.integrations);
  EXPECT_LT(r.ate_mean, 0.15) << "max " << r.ate_max;
  EXPECT_LT(r.ate_max, 0.4);
  EXPECT_GT(wallRecall(r.map, r.world->referenceMap(), r.start, 0.15), 0.8);
  std::cout << "mrpt_rbpf small_room, grid ICP, a map update per integration: ATE mean " << r.ate_mean
            << " m, max " << r.ate_max << " m\n";
}

// Odometry that reports 600 m from its origin (as the MIT CSAIL bag's does):
// the particles' grids cover the building, not the way from the origin to it,
// and the run is the one near the origin, shifted.
TEST(MrptRbpfSlam, OdometryFarFromItsOriginKeepsTheGridsSmall) {
  SlamConfig c = config("mrpt_rbpf");
  c.options.particles = 5;
  MrptRbpfSlam near_origin, far_away;
  const RunResult a = run(near_origin, c);
  const Pose2D origin(600.0, -40.0, 0.0);
  const RunResult b = run(far_away, c, 1, "", origin);
  EXPECT_EQ(b.cost.memory_bytes, a.cost.memory_bytes);
  EXPECT_LT(b.map.width() * b.map.resolution(), 60.0);
  EXPECT_EQ(b.map.width(), a.map.width());
  EXPECT_NEAR(b.map.originX(), a.map.originX() + origin.x, 1e-6);
  EXPECT_NEAR(b.map.originY(), a.map.originY() + origin.y, 1e-6);
  ASSERT_EQ(b.trajectory.size(), a.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    ASSERT_NEAR(b.trajectory[i].pose.x, a.trajectory[i].pose.x + origin.x, 1e-6) << i;
    ASSERT_NEAR(b.trajectory[i].pose.y, a.trajectory[i].pose.y + origin.y, 1e-6) << i;
  }
  EXPECT_NEAR(b.ate_mean, a.ate_mean, 1e-6);
  EXPECT_NEAR(far_away.pose().x, near_origin.pose().x + origin.x, 1e-6);
  EXPECT_NEAR(far_away.particles()[0].first.x, near_origin.particles()[0].first.x + origin.x, 1e-6);
}

TEST(MrptRbpfSlam, IsDeterministicForASeed) {
  SlamConfig c = config("mrpt_rbpf");
  c.options.particles = 5;
  c.options.seed = 7;
  MrptRbpfSlam a, b;
  const RunResult ra = run(a, c, 3);
  const RunResult rb = run(b, c, 3);
  ASSERT_EQ(ra.trajectory.size(), rb.trajectory.size());
  for (std::size_t i = 0; i < ra.trajectory.size(); ++i) {
    ASSERT_EQ(ra.trajectory[i].pose.x, rb.trajectory[i].pose.x) << i;
    ASSERT_EQ(ra.trajectory[i].pose.y, rb.trajectory[i].pose.y) << i;
  }
  EXPECT_EQ(ra.map.cells(), rb.map.cells());
}
