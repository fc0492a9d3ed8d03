#include "slam_plugins/relative_error.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace slam_plugins {

using wheelchair_hw::Pose2D;
using wheelchair_hw::StampedPose;

wheelchair_hw::JsonObject RelativeErrorResult::json() const {
  wheelchair_hw::JsonObject j;
  j.add("relations", static_cast<uint64_t>(relations))
      .add("used", static_cast<uint64_t>(used))
      .add("skipped", static_cast<uint64_t>(skipped))
      .add("reversed", static_cast<uint64_t>(reversed))
      .addRaw("trans_m", trans.json().str())
      .addRaw("rot_deg", rot.json().str())
      .addRaw("trans_sq_m2", trans_sq.json().str())
      .addRaw("rot_sq_deg2", rot_sq.json().str());
  return j;
}

std::optional<Pose2D> RelativeError::lookUp(const Trajectory& estimate, double stamp) const {
  if (options_.interpolate) {
    if (auto p = estimate.interpolate(stamp, options_.max_gap_s)) return p;
  }
  if (const StampedPose* p = estimate.nearest(stamp, options_.tolerance_s)) return p->pose;
  return std::nullopt;
}

RelativeErrorResult RelativeError::evaluate(const std::vector<Relation>& relations,
                                            const Trajectory& estimate) const {
  RelativeErrorResult r;
  r.relations = relations.size();
  for (std::size_t k = 0; k < relations.size(); ++k) {
    const Relation& rel = relations[k];
    const std::optional<Pose2D> p1 = lookUp(estimate, rel.t1), p2 = lookUp(estimate, rel.t2);
    if (!p1 || !p2) {
      r.skipped_indices.push_back(k);
      continue;
    }
    const Pose2D estimated = p1->between(*p2);
    const Pose2D e = rel.motion.inverse() * estimated;
    r.trans_errors.push_back(std::hypot(e.x, e.y));
    r.rot_errors_deg.push_back(std::fabs(e.theta) * 180.0 / M_PI);
    if (rel.reversed()) ++r.reversed;
  }
  r.used = r.trans_errors.size();
  r.skipped = r.skipped_indices.size();
  std::vector<double> trans_sq(r.trans_errors), rot_sq(r.rot_errors_deg);
  for (double& v : trans_sq) v *= v;
  for (double& v : rot_sq) v *= v;
  r.trans = ErrorStats::of(r.trans_errors);
  r.rot = ErrorStats::of(r.rot_errors_deg);
  r.trans_sq = ErrorStats::of(trans_sq);
  r.rot_sq = ErrorStats::of(rot_sq);
  return r;
}

RelativeErrorResult RelativeError::evaluate(const Trajectory& ground_truth, const Trajectory& estimate) const {
  return evaluate(relationsFromGroundTruth(ground_truth, options_.delta_s, options_.tolerance_s), estimate);
}

std::vector<Relation> RelativeError::relationsFromGroundTruth(const Trajectory& gt, double delta_s,
                                                              double max_overshoot_s) {
  if (!(delta_s > 0.0) || !std::isfinite(delta_s)) {
    throw std::invalid_argument("relation spacing delta_s must be positive, got " + std::to_string(delta_s));
  }
  constexpr double kSlack = 1e-6;
  std::vector<Relation> out;
  const auto& poses = gt.poses();
  std::size_t i = 0;
  while (i < poses.size()) {
    const double target = poses[i].stamp + delta_s;
    const auto it = std::lower_bound(poses.begin() + i + 1, poses.end(), target - kSlack,
                                     [](const StampedPose& p, double t) { return p.stamp < t; });
    if (it == poses.end()) break;
    const std::size_t j = static_cast<std::size_t>(it - poses.begin());
    if (poses[j].stamp - target <= max_overshoot_s) {
      Relation r;
      r.t1 = poses[i].stamp;
      r.t2 = poses[j].stamp;
      r.motion = poses[i].pose.between(poses[j].pose);
      out.push_back(r);
    }
    i = j;
  }
  return out;
}

}  // namespace slam_plugins
