#include "wheelchair_sim/live_simulation.h"

#include <chrono>
#include <cmath>
#include <thread>

#include "wheelchair_hw/can_clock.h"

namespace wheelchair_sim {

using wheelchair_hw::Scan;
using wheelchair_hw::WheelState;

LiveSimulation::LiveSimulation(const Options& options) : options_(options), setup_(options.setup), drive_(setup_.model()) {
  if (options_.queue_length < 1) options_.queue_length = 1;
  queues_.resize(setup_.sensors().size());
  start_ = now();
}

double LiveSimulation::now() const { return options_.clock ? options_.clock() : wheelchair_hw::steadySeconds(); }

void LiveSimulation::advance() {
  Simulation& sim = setup_.simulation();
  const double tick = sim.options().tick;
  const double target = now() - start_;
  if (target - sim.time() > options_.max_catch_up_s) start_ = now() - sim.time() - tick;  // skip the stall
  while (sim.time() + tick <= now() - start_) {
    sim.step(command_);
    drive_.wheelVelocities(sim.odometryVelocity(), left_rate_, right_rate_);
    left_angle_ += left_rate_ * tick;
    right_angle_ += right_rate_ * tick;
    for (const Scan& s : sim.scans()) {
      for (std::size_t i = 0; i < sim.sensors().size(); ++i) {
        if (sim.sensors()[i].name != s.mount.name) continue;
        std::deque<Scan>& q = queues_[i];
        if (q.size() >= options_.queue_length) {
          q.pop_front();
          ++dropped_;
        }
        q.push_back(s);
        q.back().stamp = start_ + s.stamp;
      }
    }
  }
}

WheelState LiveSimulation::wheelState() const {
  const Simulation& sim = setup_.simulation();
  const double per_radian = options_.ticks_per_revolution / (2.0 * M_PI);
  WheelState w;
  w.stamp = start_ + sim.time();
  w.left_ticks = std::llround(left_angle_ * per_radian);
  w.right_ticks = std::llround(right_angle_ * per_radian);
  w.left_velocity = left_rate_;
  w.right_velocity = right_rate_;
  w.has_ticks = true;
  w.has_velocities = true;
  return w;
}

bool LiveSimulation::waitFor(const std::function<bool()>& ready, double timeout_s) {
  const double deadline = wheelchair_hw::steadySeconds() + std::max(0.0, timeout_s);
  const double tick = setup_.simulation().options().tick;
  while (true) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      advance();
      if (ready()) return true;
    }
    const double left = deadline - wheelchair_hw::steadySeconds();
    if (left <= 0.0) return false;
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(left, tick)));
  }
}

bool LiveSimulation::nextScan(std::size_t i, Scan& scan, double timeout_s) {
  if (i >= queues_.size()) return false;
  return waitFor(
      [&] {
        if (queues_[i].empty()) return false;
        scan = std::move(queues_[i].front());
        queues_[i].pop_front();
        return true;
      },
      timeout_s);
}

bool LiveSimulation::nextWheelState(WheelState& state, double timeout_s) {
  return waitFor(
      [&] {
        const uint64_t ticks = setup_.simulation().ticks();
        if (ticks == wheel_ticks_read_) return false;
        wheel_ticks_read_ = ticks;
        state = wheelState();
        return true;
      },
      timeout_s);
}

void LiveSimulation::command(const wheelchair_hw::VelocityCommand& command) {
  std::lock_guard<std::mutex> lock(mutex_);
  advance();  // the old command up to now, the new one from here
  command_ = command;
}

wheelchair_hw::Pose2D LiveSimulation::groundTruth() {
  std::lock_guard<std::mutex> lock(mutex_);
  advance();
  return setup_.simulation().groundTruth();
}

uint64_t LiveSimulation::scansDropped() {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

}  // namespace wheelchair_sim
