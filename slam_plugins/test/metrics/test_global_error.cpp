// GlobalError: per-axis and Euclidean absolute position errors.
#include <gtest/gtest.h>

#include <cmath>

#include "slam_plugins/global_error.h"

using slam_plugins::GlobalError;
using slam_plugins::Trajectory;
using wheelchair_hw::Pose2D;
using wheelchair_hw::StampedPose;

namespace {

// Ground truth at 100 Hz for 2 s along a circle of radius 3.
Trajectory circleGt() {
  std::vector<StampedPose> g;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.01 * k, a = 0.1 * t;
    g.push_back({t, {3 * std::cos(a), 3 * std::sin(a), a + M_PI / 2}});
  }
  return Trajectory(g);
}

}  // namespace

TEST(GlobalError, ConstantOffset) {
  const Trajectory gt = circleGt();
  std::vector<StampedPose> e;
  for (int k = 0; k <= 20; ++k) {  // 10 Hz estimate, 0.3 m and -0.4 m off
    const auto& p = gt[10 * k];
    e.push_back({p.stamp, {p.pose.x + 0.3, p.pose.y - 0.4, p.pose.theta}});
  }
  const auto r = GlobalError().evaluate(gt, Trajectory(e));
  EXPECT_EQ(r.estimated, 21u);
  EXPECT_EQ(r.used, 21u);
  EXPECT_EQ(r.skipped, 0u);
  EXPECT_NEAR(r.x.mean, 0.3, 1e-12);
  EXPECT_NEAR(r.x.std, 0.0, 1e-12);
  EXPECT_NEAR(r.y.mean, 0.4, 1e-12);
  EXPECT_NEAR(r.euclidean.mean, 0.5, 1e-12);
  EXPECT_NEAR(r.euclidean.sum, 21 * 0.5, 1e-10);
  EXPECT_NEAR(r.x.sum, 21 * 0.3, 1e-10);
}

TEST(GlobalError, PerAxisMeanAndPopulationStd) {
  const Trajectory gt({{0.0, {0, 0, 0}}, {1.0, {1, 1, 0}}, {2.0, {2, 2, 0}}, {3.0, {3, 3, 0}}});
  // x errors +0.1, -0.3, +0.1, -0.3; y errors 0, 0, 0.4, 0.
  const Trajectory est({{0.0, {0.1, 0, 0}}, {1.0, {0.7, 1, 0}}, {2.0, {2.1, 2.4, 0}}, {3.0, {2.7, 3, 0}}});
  const auto r = GlobalError().evaluate(gt, est);
  EXPECT_NEAR(r.x.mean, 0.2, 1e-12);
  EXPECT_NEAR(r.x.std, 0.1, 1e-12);
  EXPECT_NEAR(r.y.mean, 0.1, 1e-12);
  EXPECT_NEAR(r.y.std, std::sqrt((3 * 0.01 + 0.09) / 4.0), 1e-12);
  EXPECT_NEAR(r.euclidean.mean, (0.1 + 0.3 + std::hypot(0.1, 0.4) + 0.3) / 4.0, 1e-12);
}

TEST(GlobalError, EstimatedPosesWithoutGroundTruthAreSkipped) {
  const Trajectory gt({{0.0, {0, 0, 0}}, {1.0, {1, 0, 0}}});
  const Trajectory est({{0.05, {0, 0, 0}}, {0.5, {5, 0, 0}}, {1.0625, {1.5, 0, 0}}, {3.0, {9, 9, 0}}});
  const auto r = GlobalError().evaluate(gt, est);
  EXPECT_EQ(r.estimated, 4u);
  EXPECT_EQ(r.used, 2u);
  EXPECT_EQ(r.skipped, 2u);
  EXPECT_NEAR(r.x.mean, 0.25, 1e-12);
  const auto none = GlobalError().evaluate(Trajectory(), est);
  EXPECT_EQ(none.skipped, 4u);
  EXPECT_TRUE(std::isnan(none.x.mean));
  EXPECT_EQ(none.euclidean.sum, 0.0);
}

TEST(GlobalError, InterpolatedGroundTruth) {
  const Trajectory gt({{0.0, {0, 0, 0}}, {1.0, {1, 2, 0}}});
  const Trajectory est({{0.5, {0.5, 1.0, 0}}});
  GlobalError::Options o;
  o.tolerance_s = 1.0;
  const auto nearest = GlobalError(o).evaluate(gt, est);
  EXPECT_NEAR(nearest.euclidean.mean, std::hypot(0.5, 1.0), 1e-12);  // tie: the pose at 0
  o.interpolate = true;
  const auto interpolated = GlobalError(o).evaluate(gt, est);
  EXPECT_NEAR(interpolated.euclidean.mean, 0.0, 1e-12);
  o.tolerance_s = 0.5;  // the neighbours are 1 s apart
  EXPECT_EQ(GlobalError(o).evaluate(gt, est).skipped, 1u);
}

TEST(GlobalError, Json) {
  const Trajectory gt({{0.0, {0, 0, 0}}});
  const std::string j = GlobalError().evaluate(gt, gt).json().str();
  for (const char* key : {"\"estimated\": 1", "\"used\": 1", "\"skipped\": 0", "\"x_m\": {", "\"y_m\": {",
                          "\"euclidean_m\": {\"count\": 1, \"mean\": 0,"}) {
    EXPECT_NE(j.find(key), std::string::npos) << key << " in " << j;
  }
}

TEST(GlobalError, AlignOriginPutsTheEstimateStartOnTheTruth) {
  // The estimate lives in a frame that starts at its first pose; the ground
  // truth starts at (-6, 1, 90°). Its drift: 0.1 m to the right of the truth
  // after the start (in the estimate's frame).
  const Trajectory gt = circleGt();
  const Pose2D start = gt[0].pose;
  std::vector<StampedPose> e;
  for (std::size_t k = 0; k < gt.size(); k += 10) {
    Pose2D local = start.between(gt[k].pose);  // the truth seen from its start
    if (k > 0) local.y -= 0.1;
    e.push_back({gt[k].stamp, local});
  }
  const Trajectory est(e);
  GlobalError::Options o;
  EXPECT_GT(GlobalError(o).evaluate(gt, est).euclidean.mean, 2.0);  // the frames differ
  o.align_origin = true;
  const auto r = GlobalError(o).evaluate(gt, est);
  EXPECT_NEAR(r.origin_alignment.x, start.x, 1e-12);
  EXPECT_NEAR(r.origin_alignment.y, start.y, 1e-12);
  EXPECT_NEAR(r.origin_alignment.theta, start.theta, 1e-12);
  EXPECT_NEAR(r.euclidean.max, 0.1, 1e-12);
  EXPECT_NEAR(r.euclidean.min, 0.0, 1e-12);
  EXPECT_NEAR(r.euclidean.sum, 0.1 * (est.size() - 1), 1e-10);
}
