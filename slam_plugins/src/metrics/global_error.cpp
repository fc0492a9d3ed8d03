#include "slam_plugins/global_error.h"

#include <cmath>
#include <optional>

namespace slam_plugins {

using wheelchair_hw::Pose2D;

wheelchair_hw::JsonObject GlobalErrorResult::json() const {
  wheelchair_hw::JsonObject j;
  j.add("estimated", static_cast<uint64_t>(estimated))
      .add("used", static_cast<uint64_t>(used))
      .add("skipped", static_cast<uint64_t>(skipped))
      .addRaw("x_m", x.json().str())
      .addRaw("y_m", y.json().str())
      .addRaw("euclidean_m", euclidean.json().str())
      .add("origin_alignment", std::vector<double>{origin_alignment.x, origin_alignment.y, origin_alignment.theta},
           "%.12g");
  return j;
}

GlobalErrorResult GlobalError::evaluate(const Trajectory& ground_truth, const Trajectory& estimate) const {
  GlobalErrorResult r;
  r.estimated = estimate.size();
  auto truth = [&](double stamp) -> std::optional<Pose2D> {
    if (options_.interpolate) return ground_truth.interpolate(stamp, options_.tolerance_s);
    if (const auto* p = ground_truth.nearest(stamp, options_.tolerance_s)) return p->pose;
    return std::nullopt;
  };
  if (options_.align_origin) {
    for (const auto& est : estimate.poses()) {
      if (const auto gt = truth(est.stamp)) {
        r.origin_alignment = *gt * est.pose.inverse();
        break;
      }
    }
  }
  std::vector<double> ex, ey, ed;
  ex.reserve(estimate.size());
  ey.reserve(estimate.size());
  ed.reserve(estimate.size());
  for (const auto& est : estimate.poses()) {
    const std::optional<Pose2D> gt = truth(est.stamp);
    if (!gt) {
      ++r.skipped;
      continue;
    }
    double x, y;
    r.origin_alignment.transformPoint(est.pose.x, est.pose.y, x, y);
    const double dx = gt->x - x, dy = gt->y - y;
    ex.push_back(std::fabs(dx));
    ey.push_back(std::fabs(dy));
    ed.push_back(std::hypot(dx, dy));
  }
  r.used = ed.size();
  r.x = ErrorStats::of(ex);
  r.y = ErrorStats::of(ey);
  r.euclidean = ErrorStats::of(ed);
  return r;
}

}  // namespace slam_plugins
