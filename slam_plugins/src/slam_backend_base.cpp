#include "slam_plugins/slam_backend_base.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace slam_plugins {

using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;
using wheelchair_hw::Scan;
using wheelchair_hw::StampedPose;

namespace {
constexpr std::size_t kNoKeyframe = std::numeric_limits<std::size_t>::max();
// A sensor's latest scan older than this (s) is left out of the merged cloud.
constexpr double kStaleScan = 0.5;

bool beyond(const Pose2D& motion, double linear, double angular) {
  return std::hypot(motion.x, motion.y) >= linear || std::fabs(motion.theta) >= angular;
}
}  // namespace

void SlamBackendBase::configure(const SlamConfig& config) {
  options_ = config.options;
  configureBackend(config);
  configured_ = true;
}

void SlamBackendBase::BeamDirections::update(const Scan& scan) {
  if (scan.angle_min == angle_min && scan.angle_increment == angle_increment && cos.size() == scan.ranges.size()) return;
  angle_min = scan.angle_min;
  angle_increment = scan.angle_increment;
  cos.resize(scan.ranges.size());
  sin.resize(scan.ranges.size());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    cos[i] = std::cos(a);
    sin[i] = std::sin(a);
  }
}

Pose2D SlamBackendBase::track(const PointCloud&, const Pose2D& predicted, const Pose2D&) { return predicted; }

PointCloud SlamBackendBase::buildCloud(const Pose2D& odometry, double stamp) {
  PointCloud cloud;
  cloud.stamp = stamp;
  const Pose2D now_inverse = odometry.inverse();
  for (const SensorScan& s : latest_) {
    if (stamp - s.scan.stamp > kStaleScan) continue;
    PointCloud::Group g;
    // Where the sensor was, seen from base_link now (odometry bridges the time between).
    g.origin = now_inverse * s.odometry * s.scan.mount.pose();
    const double lo = std::max(options_.min_range, s.scan.mount.min_range);
    const double hi = std::min(options_.max_range, s.scan.mount.max_range);
    const double c = std::cos(g.origin.theta), sn = std::sin(g.origin.theta);
    g.hits.reserve(s.scan.ranges.size());
    const double* beam_cos = s.directions.cos.data();
    const double* beam_sin = s.directions.sin.data();
    for (std::size_t i = 0; i < s.scan.ranges.size(); ++i) {
      const double r = s.scan.ranges[i];
      if (std::isnan(r) || r < lo) continue;  // NaN, negative, -inf, too close
      const double range = r >= hi ? hi : r;
      const double px = range * beam_cos[i], py = range * beam_sin[i];
      const Point2D p{g.origin.x + c * px - sn * py, g.origin.y + sn * px + c * py};
      (r >= hi ? g.misses : g.hits).push_back(p);
    }
    cloud.groups.push_back(std::move(g));
  }
  return cloud;
}

bool SlamBackendBase::addScan(const Scan& scan, const Pose2D& odometry) {
  if (!configured_) throw std::logic_error(name() + ": addScan() before configure()");
  const auto t0 = std::chrono::steady_clock::now();
  ++cost_.scans;
  if (!(scan.stamp >= last_stamp_) || !std::isfinite(scan.stamp) || !std::isfinite(odometry.x) ||
      !std::isfinite(odometry.y) || !std::isfinite(odometry.theta)) {
    ++cost_.rejected_scans;  // time going backwards or a broken odometry pose
    return false;
  }
  for (float r : scan.ranges) {
    if (std::isnan(r) || (r < 0.0f && !std::isinf(r))) ++cost_.invalid_ranges;
  }
  // Keep the newest scan of each sensor.
  bool found = false;
  for (SensorScan& s : latest_) {
    if (s.name == scan.mount.name) {
      s.scan = scan;
      s.odometry = odometry;
      s.directions.update(scan);
      found = true;
    }
  }
  if (!found) {
    latest_.push_back({scan.mount.name, scan, odometry, BeamDirections()});
    latest_.back().directions.update(scan);
  }

  const bool first = keyframes_.empty();
  const Pose2D predicted =
      first ? (options_.use_odometry ? odometry : Pose2D()) :
      (options_.use_odometry ? pose_ * odometry_.between(odometry) : pose_);
  const PointCloud cloud = buildCloud(odometry, scan.stamp);
  bool integrated = false;
  Pose2D estimate = predicted;
  if (cloud.hitCount() == 0) {
    ++cost_.rejected_scans;  // nothing to match: dead reckoning
  } else if (first) {
    estimate = integrate(cloud, predicted, odometry);
    integrated = true;
  } else if (options_.use_odometry) {
    if (beyond(integrated_odometry_.between(odometry), options_.linear_update, options_.angular_update)) {
      estimate = integrate(cloud, predicted, odometry);
      integrated = true;
    } else {
      estimate = track(cloud, predicted, odometry);
    }
  } else {
    // Without odometry every scan is matched; the map grows once the matched pose has moved enough.
    estimate = track(cloud, predicted, odometry);
    if (beyond(keyframes_.back().between(estimate), options_.linear_update, options_.angular_update)) {
      estimate = integrate(cloud, estimate, odometry);
      integrated = true;
    }
  }
  if (integrated) {
    keyframes_.push_back(estimate);
    integrated_odometry_ = odometry;
    ++cost_.integrations;
  }
  if (keyframes_.empty()) {
    entries_.push_back({scan.stamp, kNoKeyframe, estimate});
  } else {
    entries_.push_back({scan.stamp, keyframes_.size() - 1, keyframes_.back().between(estimate)});
  }
  pose_ = estimate;
  odometry_ = odometry;
  last_stamp_ = scan.stamp;

  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  cost_.total_s += dt;
  cost_.last_update_s = dt;
  cost_.max_update_s = std::max(cost_.max_update_s, dt);
  return integrated;
}

std::vector<StampedPose> SlamBackendBase::trajectory() const {
  const std::vector<Pose2D> revised = revisedKeyframes();
  std::vector<StampedPose> out;
  out.reserve(entries_.size());
  for (const Entry& e : entries_) {
    if (e.keyframe == kNoKeyframe) {
      out.push_back({e.stamp, e.offset});
    } else {
      const Pose2D& base = e.keyframe < revised.size() ? revised[e.keyframe] : keyframes_[e.keyframe];
      out.push_back({e.stamp, base * e.offset});
    }
  }
  return out;
}

CostSummary SlamBackendBase::cost() const {
  CostSummary c = cost_;
  c.memory_bytes = memoryBytes();
  return c;
}

}  // namespace slam_plugins
