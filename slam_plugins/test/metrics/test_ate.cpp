// AbsoluteTrajectoryError: SE(2) alignment, statistics, association.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slam_plugins/ate.h"

using slam_plugins::AbsoluteTrajectoryError;
using slam_plugins::Trajectory;
using wheelchair_hw::Pose2D;
using wheelchair_hw::StampedPose;

namespace {

// A curvy ground truth at 10 Hz.
std::vector<StampedPose> curvy() {
  std::vector<StampedPose> g;
  for (int k = 0; k < 80; ++k) {
    const double t = 0.1 * k;
    g.push_back({t, {2.0 * std::cos(0.4 * t) + 0.3 * t, std::sin(0.7 * t), 0.2 * t}});
  }
  return g;
}

// Every pose mapped by T (positions and headings).
std::vector<StampedPose> transformed(const std::vector<StampedPose>& in, const Pose2D& T) {
  std::vector<StampedPose> out;
  for (const auto& p : in) out.push_back({p.stamp, T * p.pose});
  return out;
}

}  // namespace

TEST(Ate, AlignmentRecoversAKnownRotationAndTranslation) {
  const auto gt = curvy();
  const Pose2D T(1.5, -2.25, 0.7);  // estimate = T⁻¹ · ground truth
  const Trajectory est(transformed(gt, T.inverse()));
  const auto r = AbsoluteTrajectoryError().evaluate(Trajectory(gt), est);
  EXPECT_EQ(r.pairs, 80u);
  EXPECT_FALSE(r.alignment_degenerate);
  EXPECT_NEAR(r.alignment.x, 1.5, 1e-12);
  EXPECT_NEAR(r.alignment.y, -2.25, 1e-12);
  EXPECT_NEAR(r.alignment.theta, 0.7, 1e-12);
  EXPECT_NEAR(r.aligned.rmse, 0.0, 1e-12);
  EXPECT_NEAR(r.aligned.max, 0.0, 1e-12);
  EXPECT_GT(r.unaligned.rmse, 1.0);
  // A rotation beyond 90°, and a negative one.
  for (double theta : {2.9, -2.0, M_PI}) {
    const Pose2D U(-0.5, 4.0, theta);
    const auto a = AbsoluteTrajectoryError().evaluate(Trajectory(gt), Trajectory(transformed(gt, U.inverse())));
    EXPECT_NEAR(std::remainder(a.alignment.theta - theta, 2 * M_PI), 0.0, 1e-12) << theta;
    EXPECT_NEAR(a.aligned.rmse, 0.0, 1e-11) << theta;
  }
}

TEST(Ate, AlignmentIsTheLeastSquaresOptimum) {
  const auto gt = curvy();
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 0.05);
  std::vector<Pose2D> from, to;
  for (const auto& p : transformed(gt, Pose2D(0.3, 0.1, -0.4))) from.push_back({p.pose.x + n(rng), p.pose.y + n(rng), 0});
  for (const auto& p : gt) to.push_back(p.pose);
  const Pose2D T = AbsoluteTrajectoryError::alignSe2(from, to);
  auto sse = [&](const Pose2D& A) {
    double s = 0;
    for (std::size_t i = 0; i < from.size(); ++i) {
      double x, y;
      A.transformPoint(from[i].x, from[i].y, x, y);
      s += (x - to[i].x) * (x - to[i].x) + (y - to[i].y) * (y - to[i].y);
    }
    return s;
  };
  const double best = sse(T);
  for (const Pose2D& d : {Pose2D(1e-4, 0, 0), Pose2D(-1e-4, 0, 0), Pose2D(0, 1e-4, 0), Pose2D(0, -1e-4, 0),
                          Pose2D(0, 0, 1e-4), Pose2D(0, 0, -1e-4)}) {
    EXPECT_GT(sse(Pose2D(T.x + d.x, T.y + d.y, T.theta + d.theta)), best);
  }
}

TEST(Ate, HandComputedStatistics) {
  // Unaligned errors 0.1, 0.2, 0.3, 0.4 m (along y).
  const Trajectory gt({{0, {0, 0, 0}}, {1, {1, 0, 0}}, {2, {2, 0, 0}}, {3, {3, 0, 0}}});
  const Trajectory est({{0, {0, 0.1, 0}}, {1, {1, 0.2, 0}}, {2, {2, 0.3, 0}}, {3, {3, 0.4, 0}}});
  const auto r = AbsoluteTrajectoryError().evaluate(gt, est);
  EXPECT_NEAR(r.unaligned.mean, 0.25, 1e-12);
  EXPECT_NEAR(r.unaligned.median, 0.25, 1e-12);
  EXPECT_NEAR(r.unaligned.max, 0.4, 1e-12);
  EXPECT_NEAR(r.unaligned.min, 0.1, 1e-12);
  EXPECT_NEAR(r.unaligned.rmse, std::sqrt(0.3 / 4), 1e-12);
  EXPECT_NEAR(r.unaligned.std, std::sqrt(0.0125), 1e-12);
  EXPECT_NEAR(r.unaligned.sse, 0.3, 1e-12);
  // The best rigid fit turns the estimate's line (slope 0.1) onto the x axis
  // about the centroids: theta = -atan(0.1); what is left is the stretch of
  // the line, sqrt(1.01) per metre: residuals |b_i|·(sqrt(1.01) − 1) for the
  // centred ground-truth points b_i = ±0.5, ±1.5.
  EXPECT_NEAR(r.alignment.theta, -std::atan(0.1), 1e-12);
  EXPECT_NEAR(r.aligned.rmse, (std::sqrt(1.01) - 1.0) * std::sqrt(1.25), 1e-12);
  EXPECT_NEAR(r.aligned.max, (std::sqrt(1.01) - 1.0) * 1.5, 1e-12);
}

TEST(Ate, DegenerateAlignmentIsAShift) {
  const Trajectory gt({{0, {1, 1, 0}}});
  const Trajectory est({{0, {0, 0, 0}}});
  const auto r = AbsoluteTrajectoryError().evaluate(gt, est);
  EXPECT_TRUE(r.alignment_degenerate);
  EXPECT_NEAR(r.alignment.x, 1.0, 1e-12);
  EXPECT_NEAR(r.alignment.y, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.alignment.theta, 0.0);
  EXPECT_NEAR(r.aligned.rmse, 0.0, 1e-12);
  EXPECT_NEAR(r.unaligned.rmse, std::sqrt(2.0), 1e-12);
  const auto empty = AbsoluteTrajectoryError().evaluate(gt, Trajectory());
  EXPECT_EQ(empty.pairs, 0u);
  EXPECT_TRUE(std::isnan(empty.aligned.rmse));
}

TEST(Ate, AssociationWithinMaxDiff) {
  std::vector<StampedPose> g;
  for (int k = 0; k <= 100; ++k) g.push_back({0.01 * k, {0.01 * k, 0, 0}});
  // 0.505 is 0.005 from two poses (the earlier is taken), 0.7149 is 0.0049
  // from 0.71, 0.9 + 0.02 = 0.92 exists, 1.2 is 0.2 after the end.
  const Trajectory est({{0.505, {0.5, 0.1, 0}}, {0.7149, {0.71, 0.1, 0}}, {0.92, {0.92, 0.1, 0}}, {1.2, {0, 0, 0}}});
  const auto r = AbsoluteTrajectoryError().evaluate(Trajectory(g), est);
  EXPECT_EQ(r.ground_truth, 101u);
  EXPECT_EQ(r.estimated, 4u);
  EXPECT_EQ(r.pairs, 3u);
  EXPECT_NEAR(r.unaligned.max, 0.1, 1e-9);
  AbsoluteTrajectoryError::Options o;
  o.max_diff_s = 0.001;
  EXPECT_EQ(AbsoluteTrajectoryError(o).evaluate(Trajectory(g), est).pairs, 1u);
}

TEST(Ate, Json) {
  const Trajectory gt({{0, {0, 0, 0}}, {1, {1, 0, 0}}});
  const std::string j = AbsoluteTrajectoryError().evaluate(gt, gt).json().str();
  for (const char* key : {"\"pairs\": 2", "\"unaligned_m\": {", "\"aligned_m\": {", "\"alignment\": [",
                          "\"alignment_degenerate\": false"}) {
    EXPECT_NE(j.find(key), std::string::npos) << key << " in " << j;
  }
}
