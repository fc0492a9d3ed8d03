// RelativeError: hand-computed cases, skipped relations, t2 < t1, relations
// made from a ground truth, JSON.
#include <gtest/gtest.h>

#include <cmath>

#include "slam_plugins/relative_error.h"

using slam_plugins::Relation;
using slam_plugins::RelativeError;
using slam_plugins::RelativeErrorResult;
using slam_plugins::Trajectory;
using wheelchair_hw::Pose2D;
using wheelchair_hw::StampedPose;

namespace {

constexpr double kDeg = 180.0 / M_PI;

Relation relation(double t1, double t2, double x, double y, double theta) {
  Relation r;
  r.t1 = t1;
  r.t2 = t2;
  r.motion = {x, y, theta};
  return r;
}

// A 2 × 2 m square driven counter-clockwise in 0.5 m steps, one pose every
// 0.5 s, turning 90° on the last step of each side; the estimate composes
// every true step with the same extra motion `eps`.
void square(const Pose2D& eps, Trajectory& gt, Trajectory& est) {
  std::vector<StampedPose> g{{0.0, {0, 0, 0}}}, e{{0.0, {0, 0, 0}}};
  for (int k = 1; k <= 16; ++k) {
    const Pose2D step(0.5, 0.0, k % 4 == 0 ? M_PI / 2 : 0.0);
    g.push_back({0.5 * k, g.back().pose * step});
    e.push_back({0.5 * k, e.back().pose * step * eps});
  }
  gt = Trajectory(g);
  est = Trajectory(e);
}

}  // namespace

TEST(RelativeError, SquareWithConstantStepErrorGivesThatError) {
  Trajectory gt, est;
  const Pose2D eps(0.02, -0.01, 1.0 / kDeg);
  square(eps, gt, est);
  const RelativeErrorResult r = RelativeError().evaluate(gt, est);  // relations every 0.5 s
  EXPECT_EQ(r.relations, 16u);
  EXPECT_EQ(r.used, 16u);
  EXPECT_EQ(r.skipped, 0u);
  // Each estimated motion is δ ⊕ eps, so e = δ⁻¹ ⊕ δ ⊕ eps = eps.
  EXPECT_NEAR(r.trans.mean, std::hypot(0.02, 0.01), 1e-12);
  EXPECT_NEAR(r.trans.std, 0.0, 1e-12);
  EXPECT_NEAR(r.rot.mean, 1.0, 1e-9);
  EXPECT_NEAR(r.rot.std, 0.0, 1e-9);
  EXPECT_NEAR(r.trans_sq.mean, 0.0005, 1e-14);
  EXPECT_NEAR(r.rot_sq.mean, 1.0, 1e-8);
  EXPECT_NEAR(r.trans.sum, 16 * std::hypot(0.02, 0.01), 1e-11);
  // The ground truth against itself: no error.
  const RelativeErrorResult zero = RelativeError().evaluate(gt, gt);
  EXPECT_NEAR(zero.trans.max, 0.0, 1e-12);
  EXPECT_NEAR(zero.rot.max, 0.0, 1e-9);
}

TEST(RelativeError, HandComputedStatisticsUsePopulationStd) {
  // Estimate: straight along x, 1 m per second, heading 0.
  const Trajectory est({{0.0, {0, 0, 0}}, {1.0, {1, 0, 0}}, {2.0, {2, 0, 0}}, {3.0, {3, 0, 0}}});
  const std::vector<Relation> rel = {relation(0, 1, 0.9, 0.0, 0.0), relation(1, 2, 0.8, 0.0, 0.1),
                                     relation(2, 3, 1.3, 0.0, -0.2)};
  const RelativeErrorResult r = RelativeError().evaluate(rel, est);
  ASSERT_EQ(r.used, 3u);
  // Translation errors 0.1, 0.2, 0.3 m. Rotation: with δ_ref = (0.8, 0, 0.1)
  // and δ* = (1, 0, 0), e = δ_ref⁻¹ ⊕ δ* has angle -0.1.
  EXPECT_NEAR(r.trans_errors[0], 0.1, 1e-12);
  EXPECT_NEAR(r.trans_errors[1], 0.2, 1e-12);
  EXPECT_NEAR(r.trans_errors[2], 0.3, 1e-12);
  EXPECT_NEAR(r.trans.mean, 0.2, 1e-12);
  EXPECT_NEAR(r.trans.std, std::sqrt(0.02 / 3.0), 1e-12);  // population; the sample std would be 0.1
  EXPECT_NEAR(r.trans.rmse, std::sqrt(0.14 / 3.0), 1e-12);
  EXPECT_NEAR(r.trans.median, 0.2, 1e-12);
  EXPECT_NEAR(r.trans.max, 0.3, 1e-12);
  const double m2 = 0.14 / 3.0;
  EXPECT_NEAR(r.trans_sq.mean, m2, 1e-12);
  EXPECT_NEAR(r.trans_sq.std,
              std::sqrt((std::pow(0.01 - m2, 2) + std::pow(0.04 - m2, 2) + std::pow(0.09 - m2, 2)) / 3.0), 1e-12);
  EXPECT_NEAR(r.rot_errors_deg[0], 0.0, 1e-12);
  EXPECT_NEAR(r.rot_errors_deg[1], 0.1 * kDeg, 1e-10);
  EXPECT_NEAR(r.rot_errors_deg[2], 0.2 * kDeg, 1e-10);
  EXPECT_NEAR(r.rot.mean, 0.1 * kDeg, 1e-10);
  EXPECT_NEAR(r.rot_sq.mean, (0.01 + 0.04) / 3.0 * kDeg * kDeg, 1e-8);
}

TEST(RelativeError, ErrorIsTheCompositionInTheReferenceEndFrame) {
  // Reference motion: 1 m forward and a 90° left turn; estimate: 1 m forward,
  // 0.1 m to the left, 80°. e = δ_ref⁻¹ ⊕ δ* is the estimated end pose seen
  // from the reference end pose: that one faces +y, so the 0.1 m offset
  // along +y lies along its x axis; the angle is -10°.
  const Trajectory est({{0.0, {0, 0, 0}}, {1.0, {1.0, 0.1, 80.0 / kDeg}}});
  const auto r = RelativeError().evaluate({relation(0, 1, 1.0, 0.0, M_PI / 2)}, est);
  const Pose2D e = Pose2D(1.0, 0.0, M_PI / 2).inverse() * Pose2D(1.0, 0.1, 80.0 / kDeg);
  EXPECT_NEAR(e.x, 0.1, 1e-12);
  EXPECT_NEAR(e.y, 0.0, 1e-12);
  EXPECT_NEAR(e.theta, -10.0 / kDeg, 1e-12);
  EXPECT_NEAR(r.trans_errors[0], 0.1, 1e-12);
  EXPECT_NEAR(r.rot_errors_deg[0], 10.0, 1e-9);
}

TEST(RelativeError, RelationsWithoutPosesAreSkippedAndCounted) {
  const Trajectory est({{0.0, {0, 0, 0}}, {1.0, {1, 0, 0}}, {2.0, {2, 0, 0}}, {3.0, {3, 0, 0}}});
  const std::vector<Relation> rel = {
      relation(0.05, 1.08, 1.0, 0, 0),  // within 0.1 s of 0 and 1: used
      relation(3.0, 5.0, 2.0, 0, 0),    // nothing at 5
      relation(1.15, 2.0, 1.0, 0, 0),   // 1.15 is 0.15 s from the nearest pose
      relation(-1.0, 0.0, 1.0, 0, 0),   // nothing at -1
      relation(2.0, 3.0, 1.5, 0, 0),    // used: error 0.5
  };
  const auto r = RelativeError().evaluate(rel, est);
  EXPECT_EQ(r.relations, 5u);
  EXPECT_EQ(r.used, 2u);
  EXPECT_EQ(r.skipped, 3u);
  EXPECT_EQ(r.skipped_indices, (std::vector<std::size_t>{1, 2, 3}));
  EXPECT_NEAR(r.trans.mean, 0.25, 1e-12);
  // A wider tolerance takes the third one.
  RelativeError::Options o;
  o.tolerance_s = 0.2;
  EXPECT_EQ(RelativeError(o).evaluate(rel, est).used, 3u);
}

TEST(RelativeError, NothingUsedGivesNullStatistics) {
  const auto r = RelativeError().evaluate({relation(10, 11, 1, 0, 0)}, Trajectory());
  EXPECT_EQ(r.skipped, 1u);
  EXPECT_EQ(r.used, 0u);
  EXPECT_TRUE(std::isnan(r.trans.mean));
  EXPECT_NE(r.json().str().find("\"mean\": null"), std::string::npos);
}

TEST(RelativeError, ReversedRelationIsUsedAsWritten) {
  // A turning estimate; the relation (t1 = 2, t2 = 1) holds the motion from
  // the pose at 2 back to the pose at 1 in the frame of the pose at 2.
  const Trajectory est({{0.0, {0, 0, 0}}, {1.0, {1, 0, 0.3}}, {2.0, {1.8, 0.6, 0.9}}});
  const Pose2D back = est[2].pose.between(est[1].pose);
  auto r = RelativeError().evaluate({relation(2, 1, back.x, back.y, back.theta)}, est);
  EXPECT_EQ(r.used, 1u);
  EXPECT_EQ(r.reversed, 1u);
  EXPECT_NEAR(r.trans.max, 0.0, 1e-12);
  EXPECT_NEAR(r.rot.max, 0.0, 1e-9);
  // Read as if it were the forward motion it is far off: nothing is swapped.
  const Pose2D fwd = est[1].pose.between(est[2].pose);
  r = RelativeError().evaluate({relation(2, 1, fwd.x, fwd.y, fwd.theta)}, est);
  EXPECT_GT(r.trans.max, 1.0);

  // With an error: the time-ordered form has the same rotational error and
  // a translational one within |rotation error| × |motion| of it.
  const Relation noisy = relation(2, 1, back.x + 0.05, back.y - 0.02, back.theta + 0.04);
  const auto as_written = RelativeError().evaluate({noisy}, est);
  const auto ordered = RelativeError().evaluate({noisy.timeOrdered()}, est);
  EXPECT_EQ(ordered.reversed, 0u);
  EXPECT_NEAR(as_written.rot.max, ordered.rot.max, 1e-9);
  EXPECT_NEAR(as_written.rot.max, 0.04 * kDeg, 1e-9);
  EXPECT_NEAR(as_written.trans.max, std::hypot(0.05, 0.02), 1e-12);
  EXPECT_NE(as_written.trans.max, ordered.trans.max);
  EXPECT_LE(std::fabs(as_written.trans.max - ordered.trans.max), 0.04 * std::hypot(back.x, back.y) + 1e-12);
}

TEST(RelativeError, RelationsFromGroundTruthEveryDelta) {
  std::vector<StampedPose> g;
  for (int k = 0; k <= 20; ++k) g.push_back({0.1 * k, {0.1 * k, 0.0, 0.0}});  // 0.0 .. 2.0 s
  const auto rel = RelativeError::relationsFromGroundTruth(Trajectory(g), 0.5);
  ASSERT_EQ(rel.size(), 4u);
  for (std::size_t i = 0; i < rel.size(); ++i) {
    EXPECT_NEAR(rel[i].t1, 0.5 * i, 1e-9);
    EXPECT_NEAR(rel[i].t2, 0.5 * (i + 1), 1e-9);
    EXPECT_NEAR(rel[i].motion.x, 0.5, 1e-12);
  }
  // A gap: 1.0 -> 2.0 overshoots 0.5 s by 0.5 s, so no relation there.
  const Trajectory gap({{0.0, {0, 0, 0}}, {0.5, {1, 0, 0}}, {1.0, {2, 0, 0}}, {2.0, {3, 0, 0}}, {2.5, {4, 0, 0}}});
  const auto r2 = RelativeError::relationsFromGroundTruth(gap, 0.5, 0.1);
  ASSERT_EQ(r2.size(), 3u);
  EXPECT_DOUBLE_EQ(r2[2].t1, 2.0);
  // Irregular stamps: the first pose at least delta later.
  const Trajectory irregular({{0.0, {0, 0, 0}}, {0.3, {0, 0, 0}}, {0.55, {0, 0, 0}}, {0.9, {0, 0, 0}},
                              {1.1, {0, 0, 0}}});
  const auto r3 = RelativeError::relationsFromGroundTruth(irregular, 0.5, 0.1);
  ASSERT_EQ(r3.size(), 2u);
  EXPECT_DOUBLE_EQ(r3[0].t2, 0.55);
  EXPECT_DOUBLE_EQ(r3[1].t1, 0.55);
  EXPECT_DOUBLE_EQ(r3[1].t2, 1.1);
  EXPECT_THROW(RelativeError::relationsFromGroundTruth(gap, 0.0), std::invalid_argument);
  EXPECT_TRUE(RelativeError::relationsFromGroundTruth(Trajectory(), 0.5).empty());
}

TEST(RelativeError, Json) {
  Trajectory gt, est;
  square(Pose2D(0.01, 0, 0), gt, est);
  const std::string j = RelativeError().evaluate(gt, est).json().str();
  for (const char* key : {"\"relations\": 16", "\"used\": 16", "\"skipped\": 0", "\"reversed\": 0", "\"trans_m\": {",
                          "\"rot_deg\": {", "\"trans_sq_m2\": {", "\"rot_sq_deg2\": {", "\"mean\": 0.01,"}) {
    EXPECT_NE(j.find(key), std::string::npos) << key << " in " << j;
  }
}

TEST(RelativeError, InterpolatedEstimateForRelationsBetweenItsPoses) {
  // The estimate has poses every 1.2 s (a motion-gated SLAM); the relation
  // names stamps between them. Straight line, 1 m/s, no error.
  const Trajectory est({{0.0, {0, 0, 0}}, {1.2, {1.2, 0, 0}}, {2.4, {2.4, 0, 0}}, {3.6, {3.6, 0, 0}}});
  const std::vector<Relation> rel = {relation(0.5, 1.7, 1.2, 0, 0), relation(3.0, 3.65, 0.65, 0, 0),
                                     relation(3.0, 5.0, 2.0, 0, 0)};
  EXPECT_EQ(RelativeError().evaluate(rel, est).used, 0u);  // nearest only: nothing within 0.1 s
  RelativeError::Options o;
  o.interpolate = true;
  const auto r = RelativeError(o).evaluate(rel, est);
  EXPECT_EQ(r.used, 2u);  // 3.65 falls back to the nearest pose (3.6); 5.0 has none
  EXPECT_EQ(r.skipped_indices, (std::vector<std::size_t>{2}));
  EXPECT_NEAR(r.trans_errors[0], 0.0, 1e-12);
  EXPECT_NEAR(r.trans_errors[1], 0.05, 1e-12);  // estimated 3.6 − 3.0 = 0.6 against 0.65
  o.max_gap_s = 1.0;  // the poses are 1.2 s apart: no interpolation
  EXPECT_EQ(RelativeError(o).evaluate(rel, est).used, 0u);
}
