// The real-time simulation behind the Hw nodelet's sim backend, on a manual
// clock: scans are due at the sensor's rate, encoder ticks integrate to the
// simulated motion, commands move the chair, bad parameters are named.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <string>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/diff_drive_odometry.h"
#include "wheelchair_sim/sim_driver_backend.h"

namespace wheelchair_sim {
namespace {

using wheelchair_hw::DriverBackend;

struct ManualClock {
  std::shared_ptr<std::atomic<double>> now = std::make_shared<std::atomic<double>>(100.0);
  std::function<double()> function() const {
    auto n = now;
    return [n] { return n->load(); };
  }
  void advance(double s) { now->store(now->load() + s); }
};

DriverBackend::Settings settings(const ManualClock& clock) {
  DriverBackend::Settings s;
  s.parameter_source = "ROS parameters of /hw";
  s.parameter_prefix = "~sim/";
  s.parameters = {{"world", std::string(WORLDS_DIR) + "/small_room.yaml"}, {"noise", "none"}};
  wheelchair_hw::SensorMount front;
  front.name = "front";
  front.x = 0.6;
  front.fov = 2.0 * M_PI;
  front.beams = 360;
  front.rate_hz = 10.0;
  s.mounts = {front};
  s.clock = clock.function();
  return s;
}

TEST(LiveSimulation, ScansAreDueAtTheSensorRateOnTheClock) {
  ManualClock clock;
  SimDriverBackend backend;
  backend.configure(settings(clock));
  auto lidar = backend.makeLidar(0);
  ASSERT_TRUE(lidar->open());
  ASSERT_TRUE(lidar->start());
  wheelchair_hw::Scan scan;
  // The clock stands still: nothing is due, the call returns at its timeout.
  EXPECT_FALSE(lidar->nextRevolution(scan, 0.05));
  clock.advance(0.25);
  ASSERT_TRUE(lidar->nextRevolution(scan, 0.05));
  const double first = scan.stamp;
  EXPECT_NEAR(first, 100.0, 1e-9);  // the first revolution at simulation time 0
  EXPECT_EQ(scan.ranges.size(), 360u);
  EXPECT_EQ(scan.mount.name, "front");
  ASSERT_TRUE(lidar->nextRevolution(scan, 0.05));
  EXPECT_NEAR(scan.stamp - first, 0.1, 1e-6);
  ASSERT_TRUE(lidar->nextRevolution(scan, 0.05));
  EXPECT_NEAR(scan.stamp - first, 0.2, 1e-6);
  EXPECT_FALSE(lidar->nextRevolution(scan, 0.05));  // the fourth is not due before 100.3
  // The small room's walls are within the range: most beams hit.
  int hits = 0;
  for (float r : scan.ranges) hits += std::isfinite(r) ? 1 : 0;
  EXPECT_GT(hits, 300);
}

TEST(LiveSimulation, EncoderTicksFollowTheWheelCommands) {
  ManualClock clock;
  SimDriverBackend backend;
  backend.configure(settings(clock));
  auto base = backend.makeBase();
  ASSERT_TRUE(base->open());
  const wheelchair_hw::Pose2D start = backend.simulation()->groundTruth();

  wheelchair_hw::DiffDriveOdometry odometry;  // the default chair, 4096 ticks per turn
  wheelchair_hw::WheelState state;
  clock.advance(0.01);
  ASSERT_TRUE(base->read(state, 0.05));
  ASSERT_TRUE(state.has_ticks);
  odometry.update(state);
  EXPECT_FALSE(base->read(state, 0.02));  // no new tick yet

  // 0.2 m/s straight ahead: both wheels at v / r.
  const double wheel = 0.2 / (0.5 * 0.368);
  ASSERT_TRUE(base->write({wheel, wheel}));
  for (int i = 0; i < 200; ++i) {  // 2 s in 10 ms steps
    clock.advance(0.01);
    ASSERT_TRUE(base->read(state, 0.05));
    odometry.update(state);
  }
  const wheelchair_hw::Pose2D end = backend.simulation()->groundTruth();
  const double travelled = std::hypot(end.x - start.x, end.y - start.y);
  // 0.5 m/s^2 up to 0.2 m/s in 0.4 s, then 1.6 s at speed: 0.36 m.
  EXPECT_NEAR(travelled, 0.36, 0.02);
  EXPECT_NEAR(odometry.distance(), travelled, 0.005);
  EXPECT_NEAR(state.left_velocity, wheel, 1e-6);
  EXPECT_GT(state.right_ticks, 0);

  // A turn on the spot: the wheels run opposite ways.
  ASSERT_TRUE(base->write({-wheel, wheel}));
  for (int i = 0; i < 100; ++i) {
    clock.advance(0.01);
    ASSERT_TRUE(base->read(state, 0.05));
    odometry.update(state);
  }
  EXPECT_GT(odometry.pose().theta, 0.1);  // counter-clockwise
  EXPECT_NEAR(odometry.pose().theta, backend.simulation()->groundTruth().theta - start.theta, 0.01);
}

TEST(LiveSimulation, ASkippedStallDoesNotReplayMinutes) {
  ManualClock clock;
  SimDriverBackend backend;
  backend.configure(settings(clock));
  auto lidar = backend.makeLidar(0);
  lidar->start();
  clock.advance(3600.0);  // an hour without a reader
  wheelchair_hw::Scan scan;
  ASSERT_TRUE(lidar->nextRevolution(scan, 0.05));
  EXPECT_GT(scan.stamp, 100.0 + 3600.0 - 1.0);
}

TEST(SimDriverBackend, BadParametersAreNamed) {
  ManualClock clock;
  auto message = [&](const std::string& key, const std::string& value) {
    DriverBackend::Settings s = settings(clock);
    s.parameters[key] = value;
    try {
      SimDriverBackend().configure(s);
    } catch (const wheelchair_hw::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("x", "left").find("~sim/x"), std::string::npos);
  EXPECT_NE(message("seed", "-3").find("~sim/seed"), std::string::npos);
  EXPECT_NE(message("colour", "red").find("~sim/colour: unknown parameter"), std::string::npos);
  EXPECT_NE(message("world", "no_such_world").find("~sim/world"), std::string::npos);
  EXPECT_NE(message("noise", "loud").find("~sim/noise"), std::string::npos);
  // A start pose inside a wall.
  EXPECT_NE(message("x", "-10.05").find("overlaps an obstacle"), std::string::npos);
}

}  // namespace
}  // namespace wheelchair_sim
