#include "slam_plugins/ate.h"

#include <cmath>
#include <stdexcept>

namespace slam_plugins {

using wheelchair_hw::Pose2D;

wheelchair_hw::JsonObject AteResult::json() const {
  wheelchair_hw::JsonObject j;
  j.add("ground_truth", static_cast<uint64_t>(ground_truth))
      .add("estimated", static_cast<uint64_t>(estimated))
      .add("pairs", static_cast<uint64_t>(pairs))
      .addRaw("unaligned_m", unaligned.json().str())
      .addRaw("aligned_m", aligned.json().str())
      .add("alignment", std::vector<double>{alignment.x, alignment.y, alignment.theta}, "%.12g")
      .add("alignment_degenerate", alignment_degenerate);
  return j;
}

Pose2D AbsoluteTrajectoryError::alignSe2(const std::vector<Pose2D>& from, const std::vector<Pose2D>& to,
                                         bool* degenerate) {
  if (from.size() != to.size()) throw std::invalid_argument("alignSe2: point lists differ in size");
  if (degenerate) *degenerate = true;
  if (from.empty()) return Pose2D();
  const double n = static_cast<double>(from.size());
  double fx = 0, fy = 0, tx = 0, ty = 0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    fx += from[i].x;
    fy += from[i].y;
    tx += to[i].x;
    ty += to[i].y;
  }
  fx /= n;
  fy /= n;
  tx /= n;
  ty /= n;
  // With centred a = from − mean, b = to − mean: minimising Σ|R a − b|² over
  // rotations R(θ) maximises Σ b·(R a) = cos θ Σ(a·b) + sin θ Σ(a × b).
  double dot = 0, cross = 0, spread = 0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const double ax = from[i].x - fx, ay = from[i].y - fy;
    const double bx = to[i].x - tx, by = to[i].y - ty;
    dot += ax * bx + ay * by;
    cross += ax * by - ay * bx;
    spread += ax * ax + ay * ay;
  }
  double theta = 0.0;
  const double scale = std::max(1.0, fx * fx + fy * fy);
  if (spread > 1e-18 * scale * n) {
    theta = std::atan2(cross, dot);
    if (degenerate) *degenerate = false;
  }
  const double c = std::cos(theta), s = std::sin(theta);
  return Pose2D(tx - (c * fx - s * fy), ty - (s * fx + c * fy), theta);
}

AteResult AbsoluteTrajectoryError::evaluate(const Trajectory& ground_truth, const Trajectory& estimate) const {
  AteResult r;
  r.ground_truth = ground_truth.size();
  r.estimated = estimate.size();
  const auto pairs = Trajectory::associate(ground_truth, estimate, options_.max_diff_s);
  r.pairs = pairs.size();
  std::vector<Pose2D> gt, est;
  gt.reserve(pairs.size());
  est.reserve(pairs.size());
  for (const auto& p : pairs) {
    gt.push_back(ground_truth[p.first].pose);
    est.push_back(estimate[p.second].pose);
  }
  r.alignment = alignSe2(est, gt, &r.alignment_degenerate);
  std::vector<double> unaligned, aligned;
  unaligned.reserve(pairs.size());
  aligned.reserve(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    unaligned.push_back(std::hypot(est[i].x - gt[i].x, est[i].y - gt[i].y));
    double ax, ay;
    r.alignment.transformPoint(est[i].x, est[i].y, ax, ay);
    aligned.push_back(std::hypot(ax - gt[i].x, ay - gt[i].y));
  }
  r.unaligned = ErrorStats::of(unaligned);
  r.aligned = ErrorStats::of(aligned);
  return r;
}

}  // namespace slam_plugins
