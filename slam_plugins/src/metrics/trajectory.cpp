#include "slam_plugins/trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wheelchair_hw/tum_file.h"

namespace slam_plugins {

using wheelchair_hw::Pose2D;
using wheelchair_hw::StampedPose;

Trajectory::Trajectory(std::vector<StampedPose> poses) : poses_(std::move(poses)) {
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    const StampedPose& p = poses_[i];
    if (!std::isfinite(p.stamp) || !std::isfinite(p.pose.x) || !std::isfinite(p.pose.y) ||
        !std::isfinite(p.pose.theta)) {
      throw std::invalid_argument("trajectory pose " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && p.stamp < poses_[i - 1].stamp) ++backward_steps_;
  }
  if (backward_steps_ > 0) {
    std::stable_sort(poses_.begin(), poses_.end(),
                     [](const StampedPose& a, const StampedPose& b) { return a.stamp < b.stamp; });
  }
}

Trajectory Trajectory::fromTumFile(const std::string& path) {
  return Trajectory(wheelchair_hw::TumFile::read(path));
}

std::optional<std::size_t> Trajectory::nearestIndex(double stamp, double tolerance) const {
  if (poses_.empty() || !std::isfinite(stamp)) return std::nullopt;
  // First pose later than `stamp`; the nearest is it or the one before it.
  const auto upper = std::upper_bound(poses_.begin(), poses_.end(), stamp,
                                      [](double t, const StampedPose& p) { return t < p.stamp; });
  const std::size_t ub = static_cast<std::size_t>(upper - poses_.begin());
  double best_diff = INFINITY;
  std::optional<std::size_t> best;
  if (ub > 0) {
    best = ub - 1;
    best_diff = stamp - poses_[ub - 1].stamp;
  }
  if (ub < poses_.size() && poses_[ub].stamp - stamp < best_diff) {
    best = ub;
    best_diff = poses_[ub].stamp - stamp;
  }
  if (!best || best_diff > tolerance) return std::nullopt;
  return best;
}

const StampedPose* Trajectory::nearest(double stamp, double tolerance) const {
  const auto i = nearestIndex(stamp, tolerance);
  return i ? &poses_[*i] : nullptr;
}

std::optional<Pose2D> Trajectory::interpolate(double stamp, double max_gap) const {
  if (poses_.empty() || !std::isfinite(stamp)) return std::nullopt;
  if (stamp < poses_.front().stamp || stamp > poses_.back().stamp) return std::nullopt;
  const auto lower = std::lower_bound(poses_.begin(), poses_.end(), stamp,
                                      [](const StampedPose& p, double t) { return p.stamp < t; });
  const StampedPose& b = *lower;
  if (b.stamp == stamp) return b.pose;
  const StampedPose& a = *(lower - 1);  // exists: stamp > front().stamp
  const double gap = b.stamp - a.stamp;
  if (gap > max_gap) return std::nullopt;
  const double f = (stamp - a.stamp) / gap;
  return Pose2D(a.pose.x + f * (b.pose.x - a.pose.x), a.pose.y + f * (b.pose.y - a.pose.y),
                wheelchair_hw::normalizeAngle(a.pose.theta +
                                              f * wheelchair_hw::normalizeAngle(b.pose.theta - a.pose.theta)));
}

std::vector<Trajectory::IndexPair> Trajectory::associate(const Trajectory& a, const Trajectory& b,
                                                         double max_diff) {
  std::vector<IndexPair> pairs;
  const bool a_drives = a.size() < b.size();
  const Trajectory& shorter = a_drives ? a : b;
  const Trajectory& longer = a_drives ? b : a;
  pairs.reserve(shorter.size());
  for (std::size_t i = 0; i < shorter.size(); ++i) {
    const auto j = longer.nearestIndex(shorter[i].stamp, max_diff);
    if (!j) continue;
    pairs.push_back(a_drives ? IndexPair{i, *j} : IndexPair{*j, i});
  }
  return pairs;
}

}  // namespace slam_plugins
