#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "wheelchair_hw/motor_commander.h"

using wheelchair_hw::MotorCommander;
using wheelchair_hw::VelocityCommand;
using wheelchair_hw::WheelCommand;

namespace {

struct Sim {
  double now = 0.0;
  MotorCommander::Options options() {
    MotorCommander::Options o = MotorCommander::Options::fromModel(wheelchair_hw::WheelchairModel());
    o.clock = [this] { return now; };
    return o;
  }
};

const double kR = 0.184, kHalf = 0.286;

// Runs the commander for `seconds` at 100 Hz, re-sending `cmd` at each step.
WheelCommand drive(Sim& sim, MotorCommander& m, VelocityCommand cmd, double seconds) {
  WheelCommand w;
  const int steps = static_cast<int>(std::lround(seconds / 0.01));
  for (int i = 0; i < steps; ++i) {
    m.command(cmd);
    sim.now += 0.01;
    w = m.update();
  }
  return w;
}

}  // namespace

TEST(MotorCommander, WheelSpeedsFromBodyVelocity) {
  Sim sim;
  MotorCommander m(sim.options());
  m.update();
  const WheelCommand w = drive(sim, m, {0.2, 0.1}, 3.0);
  EXPECT_NEAR(w.left_velocity, (0.2 - 0.1 * kHalf) / kR, 1e-9);
  EXPECT_NEAR(w.right_velocity, (0.2 + 0.1 * kHalf) / kR, 1e-9);
}

TEST(MotorCommander, VelocityLimits) {
  Sim sim;
  MotorCommander m(sim.options());
  m.update();
  drive(sim, m, {5.0, -3.0}, 5.0);
  EXPECT_NEAR(m.output().linear, 0.4, 1e-12);
  EXPECT_NEAR(m.output().angular, -0.3, 1e-12);
  drive(sim, m, {-5.0, std::nan("")}, 5.0);
  EXPECT_NEAR(m.output().linear, -0.4, 1e-12);
  EXPECT_NEAR(m.output().angular, 0.0, 1e-12);
}

TEST(MotorCommander, AccelerationLimits) {
  Sim sim;
  MotorCommander m(sim.options());
  m.update();
  drive(sim, m, {0.4, 0.3}, 0.2);
  // 0.5 m/s^2 and 1 rad/s^2 for 0.2 s.
  EXPECT_NEAR(m.output().linear, 0.1, 1e-9);
  EXPECT_NEAR(m.output().angular, 0.2, 1e-9);
  drive(sim, m, {0.4, 0.3}, 1.0);
  EXPECT_NEAR(m.output().linear, 0.4, 1e-9);
  // Deceleration is limited too when the user asks to stop.
  drive(sim, m, {0.0, 0.0}, 0.4);
  EXPECT_NEAR(m.output().linear, 0.2, 1e-9);
}

TEST(MotorCommander, WheelVelocityLimitKeepsCurvature) {
  Sim sim;
  MotorCommander::Options o = sim.options();
  o.max_wheel_velocity = 1.0;
  o.max_linear_acceleration = o.max_angular_acceleration = 0.0;  // no ramp
  MotorCommander m(o);
  m.update();
  const WheelCommand w = drive(sim, m, {0.4, 0.3}, 0.1);
  EXPECT_NEAR(std::max(std::fabs(w.left_velocity), std::fabs(w.right_velocity)), 1.0, 1e-12);
  const double want = (0.4 - 0.3 * kHalf) / (0.4 + 0.3 * kHalf);
  EXPECT_NEAR(w.left_velocity / w.right_velocity, want, 1e-12);
}

TEST(MotorCommander, EstopLatchesUntilReleased) {
  Sim sim;
  MotorCommander m(sim.options());
  m.update();
  drive(sim, m, {0.3, 0.0}, 2.0);
  EXPECT_GT(m.output().linear, 0.29);
  m.estop();
  WheelCommand w = m.update();
  EXPECT_EQ(w.left_velocity, 0.0);
  EXPECT_EQ(w.right_velocity, 0.0);
  // Commands keep coming: still zero.
  w = drive(sim, m, {0.3, 0.0}, 1.0);
  EXPECT_EQ(w.left_velocity, 0.0);
  EXPECT_TRUE(m.estopped());
  m.release();
  EXPECT_FALSE(m.estopped());
  w = m.update();
  EXPECT_EQ(w.left_velocity, 0.0);  // nothing new commanded since release
  w = drive(sim, m, {0.3, 0.0}, 0.2);
  EXPECT_NEAR(m.output().linear, 0.1, 1e-9);  // ramps up again from zero
}

TEST(MotorCommander, WatchdogOnSimulatedClock) {
  Sim sim;
  MotorCommander m(sim.options());
  m.update();
  EXPECT_EQ(m.update().left_velocity, 0.0);  // nothing commanded yet
  EXPECT_FALSE(m.watchdogTripped());
  drive(sim, m, {0.2, 0.0}, 1.0);
  const double last = sim.now;
  m.command({0.2, 0.0});
  while (sim.now - last < 0.249) {
    sim.now += 0.001;
    ASSERT_GT(m.update().left_velocity, 0.0) << "zeroed early at " << sim.now - last;
  }
  sim.now = last + 0.2500001;
  const WheelCommand w = m.update();
  EXPECT_EQ(w.left_velocity, 0.0);
  EXPECT_EQ(w.right_velocity, 0.0);
  EXPECT_TRUE(m.watchdogTripped());
  EXPECT_EQ(m.watchdogTrips(), 1u);
  m.update();
  EXPECT_EQ(m.watchdogTrips(), 1u);
  // A new command clears the trip, ramping from zero.
  m.command({0.2, 0.0});
  sim.now += 0.01;
  m.update();
  EXPECT_FALSE(m.watchdogTripped());
  EXPECT_NEAR(m.output().linear, 0.005, 1e-9);
}

// Real time: a 1 kHz control loop thread; commands at 50 Hz, then none. The
// reaction (first zero output) is measured on steady_clock from the last
// command; on a loaded machine a run may be disturbed, so up to 3 tries.
TEST(MotorCommander, WatchdogZeroesAfterQuarterSecondRealTime) {
  using Clock = std::chrono::steady_clock;
  double measured = -1.0;
  for (int attempt = 0; attempt < 3; ++attempt) {
    MotorCommander::Options o = MotorCommander::Options::fromModel(wheelchair_hw::WheelchairModel());
    MotorCommander m(o);
    std::atomic<bool> stop{false};
    std::atomic<int64_t> zero_at{0};  // steady_clock ticks of the first zero after commanding
    std::atomic<bool> armed{false};
    std::thread loop([&] {
      auto next = Clock::now();
      while (!stop) {
        const WheelCommand w = m.update();
        if (armed && zero_at == 0 && w.left_velocity == 0.0 && w.right_velocity == 0.0) {
          zero_at = Clock::now().time_since_epoch().count();
        }
        next += std::chrono::microseconds(1000);
        std::this_thread::sleep_until(next);
      }
    });
    Clock::time_point last;
    for (int i = 0; i < 10; ++i) {
      last = Clock::now();
      m.command({0.3, 0.0});
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (i == 1) armed = true;  // the output is non-zero by now
    }
    last = Clock::now();
    m.command({0.3, 0.0});
    const auto give_up = last + std::chrono::milliseconds(600);
    while (zero_at == 0 && Clock::now() < give_up) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    stop = true;
    loop.join();
    if (zero_at == 0) continue;
    measured = std::chrono::duration<double>(Clock::time_point(Clock::duration(zero_at.load())) - last).count();
    std::printf("[ watchdog ] attempt %d: zero %.1f ms after the last command\n", attempt + 1, measured * 1e3);
    if (std::fabs(measured - 0.25) <= 0.020) break;
  }
  EXPECT_NEAR(measured, 0.25, 0.020);
  RecordProperty("watchdog_reaction_ms", std::to_string(measured * 1e3));
}
