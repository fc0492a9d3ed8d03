#include "wheelchair_sim/simulation.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "wheelchair_hw/config_error.h"

namespace wheelchair_sim {

using wheelchair_hw::ConfigError;
using wheelchair_hw::Pose2D;
using wheelchair_hw::Scan;
using wheelchair_hw::SensorMount;
using wheelchair_hw::VelocityCommand;

Simulation::Simulation(std::shared_ptr<const World> world, const wheelchair_hw::WheelchairModel& model,
                       std::vector<SensorMount> sensors, std::unique_ptr<OdometryNoise> noise, const Options& options)
    : world_(std::move(world)),
      drive_(model),
      sensors_(std::move(sensors)),
      noise_(std::move(noise)),
      options_(options),
      footprint_(world_->collisionGrid(model.height), model.footprint),
      odometry_random_(options.seed, 0),
      truth_(options.start) {
  if (!(options_.tick > 0.0)) throw std::invalid_argument("simulation tick must be positive");
  if (!noise_) throw std::invalid_argument("simulation needs an odometry noise model");
  std::ostringstream where;
  where << "start pose (" << truth_.x << ", " << truth_.y << ", " << truth_.theta << ")";
  if (footprint_.collides(truth_)) {
    throw ConfigError(world_->name(), where.str(), "the chair's footprint overlaps an obstacle");
  }
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    const SensorMount& m = sensors_[i];
    const ObstacleGrid& slice = world_->sliceAt(m.z);
    Sensor s{&slice, RayCaster(slice), Random(options_.seed, i + 1), {}, {}, {}, {}, {}, 0};
    s.cos_beam.resize(m.beams);
    s.sin_beam.resize(m.beams);
    s.dir_x.resize(m.beams);
    s.dir_y.resize(m.beams);
    s.range.resize(m.beams);
    for (int b = 0; b < m.beams; ++b) {
      const double a = m.yaw + m.angleMin() + b * m.angleIncrement();
      s.cos_beam[b] = std::cos(a);
      s.sin_beam[b] = std::sin(a);
    }
    double sx, sy;
    truth_.transformPoint(m.x, m.y, sx, sy);
    if (slice.occupiedAt(sx, sy)) {
      throw ConfigError(world_->name(), "sensor '" + m.name + "'",
                        "mounted inside an obstacle at the " + where.str());
    }
    state_.push_back(std::move(s));
  }
}

void Simulation::castScan(std::size_t i, const Pose2D& chair, bool with_noise, Scan& out) {
  const SensorMount& m = sensors_[i];
  Sensor& s = state_[i];
  out.mount = m;
  out.angle_min = m.angleMin();
  out.angle_increment = m.angleIncrement();
  out.scan_time = 1.0 / m.rate_hz;
  out.ranges.resize(m.beams);
  double sx, sy;
  chair.transformPoint(m.x, m.y, sx, sy);
  const double c = std::cos(chair.theta), sn = std::sin(chair.theta);
  for (int b = 0; b < m.beams; ++b) {
    s.dir_x[b] = c * s.cos_beam[b] - sn * s.sin_beam[b];
    s.dir_y[b] = sn * s.cos_beam[b] + c * s.sin_beam[b];
  }
  s.caster.castFan(sx, sy, s.dir_x.data(), s.dir_y.data(), m.beams, m.max_range, s.range.data());
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (int b = 0; b < m.beams; ++b) {
    double r = s.range[b];
    // One draw per beam whatever it hits, so streams stay aligned across worlds.
    const double n = with_noise ? s.random.normal() : 0.0;
    if (std::isinf(r)) {
      out.ranges[b] = kInf;
    } else if (r < m.min_range) {
      out.ranges[b] = -kInf;  // REP-117: too close to measure
    } else {
      r += m.noise_std * n;
      r = r > m.max_range ? m.max_range : r;
      out.ranges[b] = static_cast<float>(r < m.min_range ? m.min_range : r);
    }
  }
}

void Simulation::step(const VelocityCommand& command) {
  const double dt = options_.tick;
  const double t0 = time();
  const double t1 = static_cast<double>(ticks_ + 1) * dt;

  VelocityCommand v = drive_.accelerate(velocity_, command, dt);
  Pose2D next = DiffDrive::integrate(truth_, v, dt);
  if (footprint_.collides(next)) {
    // Blocked: the chair stays put; moving away again is allowed.
    if (t0 - last_contact_ > 0.5) ++collisions_;
    last_contact_ = t0;
    in_contact_ = true;
    v = {0.0, 0.0};
    next = truth_;
  } else {
    in_contact_ = false;
  }

  due_.clear();
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    Sensor& s = state_[i];
    const double rate = sensors_[i].rate_hz;
    while (true) {
      const double stamp = static_cast<double>(s.scans_done) / rate;
      if (stamp > t1 + 1e-9) break;
      // The pose at the scan's own time along this tick's arc.
      const Pose2D at = DiffDrive::integrate(truth_, v, std::fmax(0.0, stamp - t0));
      due_.emplace_back();
      castScan(i, at, true, due_.back());
      due_.back().stamp = stamp;
      ++s.scans_done;
      ++scans_produced_;
    }
  }

  const Pose2D increment = truth_.between(next);
  const Pose2D noisy = noise_->apply(increment, odometry_random_);
  odometry_ = odometry_ * noisy;
  odometry_velocity_ = {noisy.x / dt, noisy.theta / dt};
  truth_ = next;
  velocity_ = v;
  ++ticks_;
}

}  // namespace wheelchair_sim
