// PlacementObjective: eq. 4.11 by hand, the other kinds, coverage, options.
#include <gtest/gtest.h>

#include <cmath>

#include "slam_plugins/placement_objective.h"
#include "wheelchair_hw/config_error.h"

using slam_plugins::ObjectiveResult;
using slam_plugins::PlacementObjective;
using slam_plugins::Trajectory;
using wheelchair_hw::StampedPose;

namespace {

// Ground truth: along x at 1 m/s, 10 Hz, 0 .. 2 s. Estimate: x scaled by
// 1.1 (odometry-like scale error), same stamps.
void scaled(Trajectory& gt, Trajectory& est, int last = 20) {
  std::vector<StampedPose> g, e;
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;
    g.push_back({t, {t, 0, 0}});
    if (k <= last) e.push_back({t, {1.1 * t, 0, 0}});
  }
  gt = Trajectory(g);
  est = Trajectory(e);
}

PlacementObjective::Options kind(const std::string& name) {
  PlacementObjective::Options o;
  o.kind = name;
  return o;
}

}  // namespace

TEST(PlacementObjective, Eq411ByHand) {
  Trajectory gt, est;
  scaled(gt, est);
  const ObjectiveResult r = PlacementObjective().evaluate(gt, est);
  ASSERT_TRUE(r.valid) << r.reason;
  // 4 relations of 0.5 m, each estimated as 0.55 m: ½·4·0.05 = 0.1.
  EXPECT_EQ(r.relative.relations, 4u);
  EXPECT_NEAR(r.relative_term, 0.1, 1e-12);
  // |0.1·t| summed over the 21 estimated poses: 0.01·(0 + 1 + … + 20) = 2.1; half of it.
  EXPECT_NEAR(r.global_term, 1.05, 1e-12);
  EXPECT_NEAR(r.value, 1.15, 1e-12);
  EXPECT_NEAR(r.coverage, 1.0, 1e-12);
}

TEST(PlacementObjective, OtherKinds) {
  Trajectory gt, est;
  scaled(gt, est);
  EXPECT_NEAR(PlacementObjective(kind("rpe")).evaluate(gt, est).value, 0.05, 1e-12);
  // Collinear along x: the best rigid fit is a shift; residuals 0.1·(t − 1).
  const double ate = 0.1 * 0.1 * std::sqrt((21.0 * 21.0 - 1.0) / 12.0);
  EXPECT_NEAR(PlacementObjective(kind("ate_rmse")).evaluate(gt, est).value, ate, 1e-12);
  // Default weights: eq. 4.11.
  EXPECT_NEAR(PlacementObjective(kind("weighted")).evaluate(gt, est).value, 1.15, 1e-12);
  auto o = kind("weighted");
  o.w_relative = 0;
  o.w_global = 0;
  o.w_ate = 2;
  o.w_rotation = 5;  // no rotation error here
  EXPECT_NEAR(PlacementObjective(o).evaluate(gt, est).value, 2 * ate, 1e-12);
  o.w_relative = 1;
  o.w_ate = 0;
  EXPECT_NEAR(PlacementObjective(o).evaluate(gt, est).value, 0.2, 1e-12);
  EXPECT_EQ(PlacementObjective::kinds().size(), 4u);
}

TEST(PlacementObjective, ShortEstimateIsInvalidNotCheap) {
  Trajectory gt, est;
  scaled(gt, est, 10);  // the SLAM stopped after 1 s
  const ObjectiveResult r = PlacementObjective().evaluate(gt, est);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(std::isinf(r.value));
  EXPECT_NEAR(r.coverage, 0.5, 1e-12);
  EXPECT_NE(r.reason.find("2 of 4 relations"), std::string::npos) << r.reason;
  auto o = kind("eq4_11");
  o.min_coverage = 0.0;
  const ObjectiveResult loose = PlacementObjective(o).evaluate(gt, est);
  EXPECT_TRUE(loose.valid);
  EXPECT_NEAR(loose.value, 0.5 * 2 * 0.05 + 0.5 * 0.01 * 55, 1e-12);
  // Nothing at all: invalid even without a coverage limit.
  const ObjectiveResult none = PlacementObjective(o).evaluate(gt, Trajectory());
  EXPECT_FALSE(none.valid);
  EXPECT_NE(none.json().str().find("\"value\": null"), std::string::npos);
}

TEST(PlacementObjective, BadOptionsNameTheKey) {
  try {
    PlacementObjective(kind("rmse"));
    FAIL();
  } catch (const wheelchair_hw::ConfigError& e) {
    EXPECT_EQ(e.key(), "kind");
    EXPECT_NE(std::string(e.what()).find("eq4_11, rpe, ate_rmse, weighted"), std::string::npos) << e.what();
  }
  auto o = kind("weighted");
  o.w_global = -1;
  try {
    PlacementObjective p(o);
    FAIL();
  } catch (const wheelchair_hw::ConfigError& e) {
    EXPECT_EQ(e.key(), "w_global");
  }
  o = kind("eq4_11");
  o.relation_delta_s = 0;
  EXPECT_THROW(PlacementObjective p(o), wheelchair_hw::ConfigError);
  o = kind("eq4_11");
  o.min_coverage = 1.5;
  EXPECT_THROW(PlacementObjective p(o), wheelchair_hw::ConfigError);
}

TEST(PlacementObjective, Json) {
  Trajectory gt, est;
  scaled(gt, est);
  const std::string j = PlacementObjective().evaluate(gt, est).json().str();
  for (const char* key : {"\"kind\": \"eq4_11\"", "\"value\": 1.15,", "\"valid\": true", "\"relative_term_m\": 0.1,",
                          "\"global_term_m\": 1.05,", "\"relations\": 4", "\"poses_used\": 21"}) {
    EXPECT_NE(j.find(key), std::string::npos) << key << " in " << j;
  }
}

TEST(PlacementObjective, EstimateInItsOwnFrame) {
  // The same scale error, but the estimate starts at 0 while the ground
  // truth starts at (-6, 0): by default the start is put on the truth.
  Trajectory gt0, est;
  scaled(gt0, est);
  std::vector<StampedPose> g;
  for (const auto& p : gt0.poses()) g.push_back({p.stamp, {p.pose.x - 6.0, p.pose.y, p.pose.theta}});
  const Trajectory gt(g);
  const ObjectiveResult r = PlacementObjective().evaluate(gt, est);
  EXPECT_NEAR(r.value, 1.15, 1e-12);
  EXPECT_TRUE(r.align_origin);
  auto o = kind("eq4_11");
  o.align_origin = false;
  EXPECT_GT(PlacementObjective(o).evaluate(gt, est).value, 60.0);  // ½·21·~6 m
}

TEST(PlacementObjective, GlobalTermOnACoarserGrid) {
  Trajectory gt, est;
  scaled(gt, est);  // 10 Hz estimate
  auto o = kind("eq4_11");
  o.global_every_s = 0.5;  // t = 0, 0.5, 1, 1.5, 2: ½·0.1·(0 + 0.5 + 1 + 1.5 + 2) = 0.25
  const ObjectiveResult r = PlacementObjective(o).evaluate(gt, est);
  EXPECT_EQ(r.global.used, 5u);
  EXPECT_NEAR(r.global_term, 0.25, 1e-12);
  EXPECT_NEAR(r.value, 0.35, 1e-12);
  o.global_every_s = -1;
  EXPECT_THROW(PlacementObjective p(o), wheelchair_hw::ConfigError);
}
