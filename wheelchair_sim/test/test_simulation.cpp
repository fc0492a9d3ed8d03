#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/sensor_config.h"
#include "wheelchair_sim/circuit.h"
#include "wheelchair_sim/circuit_runner.h"
#include "wheelchair_sim/cmd_vel_replay_circuit.h"
#include "wheelchair_sim/grid_world.h"
#include "wheelchair_sim/simulation.h"
#include "wheelchair_sim/waypoint_circuit.h"

using namespace wheelchair_sim;
using wheelchair_hw::Pose2D;
using wheelchair_hw::Scan;
using wheelchair_hw::SensorConfig;
using wheelchair_hw::SensorMount;
using wheelchair_hw::VelocityCommand;
using wheelchair_hw::WheelchairModel;

namespace {
// The dissertation's small room: interior x in [-10, 10], y in [-4, 4], walls 0.1 m.
std::shared_ptr<World> smallRoom() {
  const double res = 0.05;
  wheelchair_hw::OccupancyGrid g(424, 168, res, -10.6, -4.2, wheelchair_hw::OccupancyGrid::kFree);
  for (int cy = 0; cy < g.height(); ++cy) {
    for (int cx = 0; cx < g.width(); ++cx) {
      const double x = g.centreX(cx), y = g.centreY(cy);
      const bool inside = std::fabs(x) < 10.0 && std::fabs(y) < 4.0;
      const bool wall = !inside && std::fabs(x) < 10.1 && std::fabs(y) < 4.1;
      if (wall) g.set(cx, cy, wheelchair_hw::OccupancyGrid::kOccupied);
      if (!inside && !wall) g.set(cx, cy, wheelchair_hw::OccupancyGrid::kUnknown);
    }
  }
  return std::make_shared<GridWorld>("test_room", g);
}

Simulation makeSim(std::shared_ptr<World> world, std::vector<SensorMount> sensors, uint64_t seed,
                   const Pose2D& start = {-6.0, 0.0, 0.0}, const std::string& noise = "thesis") {
  Simulation::Options o;
  o.seed = seed;
  o.start = start;
  return Simulation(world, WheelchairModel(), std::move(sensors), OdometryNoise::create(noise), o);
}

struct Recorder : CircuitRunner::Listener {
  std::vector<Scan> scans;
  std::vector<Pose2D> truth, odom;
  void onScan(const Simulation&, const Scan& s) override { scans.push_back(s); }
  void onTick(const Simulation& sim, const VelocityCommand&) override {
    truth.push_back(sim.groundTruth());
    odom.push_back(sim.odometry());
  }
};
}  // namespace

TEST(Simulation, ScansSeeTheRoomWallsFromTheStart) {
  const WheelchairModel model;
  SensorMount m = SensorConfig::defaultSensor(model);  // front centre at x = 0.545, 180°
  m.noise_std = 0.0;
  m.beams = 181;
  m.max_range = 20.0;
  Simulation sim = makeSim(smallRoom(), {m}, 1, {-6.0, 0.0, 0.0}, "none");
  sim.step({0.0, 0.0});
  ASSERT_EQ(sim.scans().size(), 1u);
  const Scan& s = sim.scans()[0];
  EXPECT_DOUBLE_EQ(s.stamp, 0.0);
  ASSERT_EQ(s.ranges.size(), 181u);
  // Beam 90 points straight ahead: wall at x = 10 from the sensor at x = -5.455.
  EXPECT_NEAR(s.ranges[90], 10.0 - (-6.0 + 0.545), 1e-4);
  // Beams 0 and 180 point right and left: walls at y = -4 and 4.
  EXPECT_NEAR(s.ranges[0], 4.0, 1e-4);
  EXPECT_NEAR(s.ranges[180], 4.0, 1e-4);
}

TEST(Simulation, SameSeedIsBitIdenticalAndSeedsDiffer) {
  const WheelchairModel model;
  auto run = [&](uint64_t seed) {
    auto sensors = SensorConfig::parse(
        "sensors:\n  - {name: a, s: 0.36, fov_deg: 180, beams: 90, rate_hz: 10}\n"
        "  - {name: b, s: 2.0, yaw_deg: 180, fov_deg: 270, beams: 120, rate_hz: 30}\n",
        "t.yaml", model);
    Simulation sim = makeSim(smallRoom(), sensors, seed);
    auto circuit = Circuit::load("back_and_forth", model);
    Recorder rec;
    CircuitRunner::run(sim, *circuit, &rec);
    return rec;
  };
  const Recorder a = run(7), b = run(7), c = run(8);
  ASSERT_EQ(a.scans.size(), b.scans.size());
  ASSERT_GT(a.scans.size(), 100u);
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    ASSERT_EQ(a.scans[i].stamp, b.scans[i].stamp);
    ASSERT_EQ(0, std::memcmp(a.scans[i].ranges.data(), b.scans[i].ranges.data(), a.scans[i].ranges.size() * 4));
  }
  for (std::size_t i = 0; i < a.odom.size(); ++i) {
    ASSERT_EQ(a.odom[i].x, b.odom[i].x);
    ASSERT_EQ(a.odom[i].theta, b.odom[i].theta);
  }
  // Ground truth follows the same course whatever the seed (the controller uses ground truth),
  // but odometry and ranges differ.
  EXPECT_NE(a.odom.back().x, c.odom.back().x);
  EXPECT_NE(0, std::memcmp(a.scans[5].ranges.data(), c.scans[5].ranges.data(), a.scans[5].ranges.size() * 4));
}

TEST(Simulation, SensorsRunAtTheirOwnRates) {
  const WheelchairModel model;
  auto sensors = SensorConfig::parse(
      "sensors:\n  - {name: slow, s: 0.36, rate_hz: 10}\n  - {name: fast, s: 2.0, yaw_deg: 180, rate_hz: 30}\n",
      "t.yaml", model);
  Simulation sim = makeSim(smallRoom(), sensors, 1);
  std::vector<double> slow, fast;
  for (int i = 0; i < 300; ++i) {  // 3 s
    sim.step({0.2, 0.1});
    for (const Scan& s : sim.scans()) (s.mount.name == "slow" ? slow : fast).push_back(s.stamp);
  }
  EXPECT_EQ(slow.size(), 31u);  // t = 0, 0.1, ..., 3.0
  EXPECT_EQ(fast.size(), 91u);
  for (std::size_t i = 0; i < fast.size(); ++i) EXPECT_NEAR(fast[i], i / 30.0, 1e-12);
}

TEST(Simulation, BackAndForthReturnsToItsStart) {
  const WheelchairModel model;
  Simulation sim = makeSim(smallRoom(), SensorConfig::defaults(model), 1);
  auto circuit = Circuit::load("back_and_forth", model);
  Recorder rec;
  const CircuitRunner::Result r = CircuitRunner::run(sim, *circuit, &rec);
  EXPECT_TRUE(r.finished);
  EXPECT_EQ(r.collisions, 0);
  // 24 m at 0.4 m/s plus one half turn at 0.3 rad/s, and some ramping.
  EXPECT_GT(r.sim_s, 24.0 / 0.4 + M_PI / 0.3);
  EXPECT_LT(r.sim_s, 24.0 / 0.4 + M_PI / 0.3 + 5.0);
  EXPECT_NEAR(sim.groundTruth().x, -6.0, 0.06);
  EXPECT_NEAR(sim.groundTruth().y, 0.0, 0.03);
  double max_y = 0.0, max_x = -100.0;
  for (const Pose2D& p : rec.truth) {
    max_y = std::max(max_y, std::fabs(p.y));
    max_x = std::max(max_x, p.x);
  }
  EXPECT_LT(max_y, 0.05);  // stays on the line
  EXPECT_NEAR(max_x, 6.0, 0.06);
  // The thesis odometry underestimates motion by a quarter: it has travelled about 0.75 of the way.
  double odom_len = 0.0, true_len = 0.0;
  for (std::size_t i = 1; i < rec.truth.size(); ++i) {
    true_len += std::hypot(rec.truth[i].x - rec.truth[i - 1].x, rec.truth[i].y - rec.truth[i - 1].y);
    odom_len += std::hypot(rec.odom[i].x - rec.odom[i - 1].x, rec.odom[i].y - rec.odom[i - 1].y);
  }
  EXPECT_NEAR(true_len, 24.0, 0.2);
  EXPECT_GT(odom_len, 0.6 * true_len);
  EXPECT_LT(odom_len, 0.95 * true_len);
}

TEST(Simulation, RespectsVelocityAndAccelerationLimits) {
  Simulation sim = makeSim(smallRoom(), {}, 1);
  sim.step({5.0, -9.0});  // far above the limits
  EXPECT_NEAR(sim.velocity().linear, 0.5 * 0.01, 1e-12);   // 0.5 m/s² for one tick
  EXPECT_NEAR(sim.velocity().angular, -1.0 * 0.01, 1e-12);  // 1 rad/s²
  for (int i = 0; i < 200; ++i) sim.step({5.0, -9.0});
  EXPECT_NEAR(sim.velocity().linear, 0.4, 1e-12);
  EXPECT_NEAR(sim.velocity().angular, -0.3, 1e-12);
  sim.step({NAN, NAN});  // NaN commands count as stop
  EXPECT_NEAR(sim.velocity().linear, 0.4 - 0.005, 1e-12);
  EXPECT_TRUE(std::isfinite(sim.groundTruth().x));
}

TEST(Simulation, DetectsAndReportsCollisionWithAWall) {
  Simulation sim = makeSim(smallRoom(), {}, 1, {8.0, 0.0, 0.0});
  for (int i = 0; i < 1500; ++i) sim.step({0.4, 0.0});  // drive into the x = 10 wall
  EXPECT_EQ(sim.collisions(), 1);
  EXPECT_TRUE(sim.inContact());
  // Front of the footprint (0.7 m ahead of base_link) stopped at the wall.
  EXPECT_NEAR(sim.groundTruth().x + 0.7, 10.0, 0.08);
  EXPECT_LT(sim.groundTruth().x + 0.7, 10.0);
  for (int i = 0; i < 200; ++i) sim.step({-0.4, 0.0});  // backing off is allowed
  EXPECT_FALSE(sim.inContact());
  EXPECT_NEAR(sim.groundTruth().x, 9.3 - 0.16 - 1.2 * 0.4, 0.08);
  // Driving into the wall again is a second collision.
  for (int i = 0; i < 600; ++i) sim.step({0.4, 0.0});
  EXPECT_EQ(sim.collisions(), 2);
}

TEST(Simulation, RejectsStartInCollisionAndSensorInsideAWall) {
  EXPECT_THROW(makeSim(smallRoom(), {}, 1, {9.6, 0.0, 0.0}), wheelchair_hw::ConfigError);
  // A small chair next to the y = 4 wall with a sensor 0.36 m to its left: inside the wall.
  WheelchairModel tiny;
  tiny.footprint = wheelchair_hw::Polygon({{-0.05, -0.05}, {0.05, -0.05}, {0.05, 0.05}, {-0.05, 0.05}});
  SensorMount m = SensorConfig::defaultSensor(tiny);
  m.name = "left_laser";
  m.x = 0.0;
  m.y = 0.36;
  Simulation::Options o;
  o.start = {0.0, 3.7, 0.0};
  try {
    Simulation sim(smallRoom(), tiny, {m}, OdometryNoise::create("none"), o);
    FAIL() << "no error for a sensor inside the wall";
  } catch (const wheelchair_hw::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("left_laser"), std::string::npos) << e.what();
  }
}

TEST(Simulation, NoReturnIsInfinityAndTooCloseIsMinusInfinity) {
  const WheelchairModel model;
  SensorMount m = SensorConfig::defaultSensor(model);
  m.max_range = 3.0;
  m.min_range = 0.5;
  m.fov = 2 * M_PI;
  m.beams = 360;
  m.noise_std = 0.0;
  // Chair near the y = 4 wall: the left beam is within 0.5 m.
  Simulation sim = makeSim(smallRoom(), {m}, 1, {0.0, 3.45, 0.0}, "none");
  sim.step({0.0, 0.0});
  const Scan& s = sim.scans()[0];
  // angle_min = -pi; beam 270 points at +90°: the wall at y = 4 is 0.55 - 0 = 0.55 m away.
  EXPECT_NEAR(s.ranges[270], 4.0 - 3.45, 1e-4);
  // Beam 180 points forward: the x = 10 wall is 9.5 m away, beyond max range.
  EXPECT_TRUE(std::isinf(s.ranges[180]) && s.ranges[180] > 0);
  sim = makeSim(smallRoom(), {m}, 1, {0.0, 3.6, 0.0}, "none");
  sim.step({0.0, 0.0});
  EXPECT_TRUE(std::isinf(sim.scans()[0].ranges[270]) && sim.scans()[0].ranges[270] < 0);
}

TEST(Circuits, WaypointLoopAndCmdVelReplay) {
  const WheelchairModel model;
  LineFollower::Options o;
  WaypointCircuit loop("square", {{-2, -2}, {2, -2}, {2, 2}, {-2, 2}}, 2, true, o, 0.0);
  Pose2D start;
  ASSERT_TRUE(loop.start(start));
  EXPECT_NEAR(start.theta, 0.0, 1e-12);
  Simulation sim = makeSim(smallRoom(), {}, 1, start);
  const CircuitRunner::Result r = CircuitRunner::run(sim, loop, nullptr);
  EXPECT_TRUE(r.finished);
  EXPECT_NEAR(sim.groundTruth().x, -2.0, 0.06);
  EXPECT_NEAR(sim.groundTruth().y, -2.0, 0.06);
  EXPECT_GT(r.sim_s, 32.0 / 0.4);

  CmdVelReplayCircuit replay("r", {{0.0, {0.4, 0.0}}, {2.0, {0.0, 0.3}}, {4.0, {0.0, 0.0}}}, true, {0, 0, 0}, 1.0);
  Simulation sim2 = makeSim(smallRoom(), {}, 1, {0, 0, 0});
  const CircuitRunner::Result r2 = CircuitRunner::run(sim2, replay, nullptr);
  EXPECT_TRUE(r2.finished);
  EXPECT_NEAR(r2.sim_s, 5.0, 0.03);
  // 0.64 m by t = 2 (0.8 s ramp to 0.4 m/s), 0.16 m more while braking; the turn ramps
  // to 0.3 rad/s in 0.3 s, holds to t = 4 and brakes: 0.6 rad.
  EXPECT_NEAR(sim2.groundTruth().x, 0.79, 0.02);
  EXPECT_NEAR(sim2.groundTruth().theta, 0.6, 0.01);
}
