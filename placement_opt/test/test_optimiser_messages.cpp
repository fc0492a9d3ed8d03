// The Optimiser nodelet's messages, built without a ROS master.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "optimiser_messages.h"
#include "placement_opt/state_space.h"

namespace placement_opt {
namespace {

using visualization_msgs::Marker;

const Marker* find(const visualization_msgs::MarkerArray& a, const std::string& ns, int id) {
  for (const Marker& m : a.markers) {
    if (m.ns == ns && m.id == id) return &m;
  }
  return nullptr;
}

TEST(ProgressJson, WithoutBestHasNulls) {
  OptimisationRun::Progress p;
  p.optimiser = "hill_climber";
  p.used = 3;
  p.budget = 6;
  const YAML::Node j = YAML::Load(progressJson(p));
  EXPECT_EQ(j["optimiser"].as<std::string>(), "hill_climber");
  EXPECT_EQ(j["used"].as<int>(), 3);
  EXPECT_EQ(j["budget"].as<int>(), 6);
  EXPECT_TRUE(j["best_value"].IsNull());
  EXPECT_TRUE(j["best"].IsNull());
  EXPECT_TRUE(j["eta_s"].IsNull());  // unknown
}

TEST(ProgressJson, IsOneLineWithTheBestState) {
  OptimisationRun::Progress p;
  p.optimiser = "hill_climber";
  p.used = 5;
  p.budget = 6;
  p.eta_s = 12.5;
  p.has_best = true;
  p.best_value = 7.25;
  SensorGene a, b;
  a.s = 0.4;
  a.yaw_deg = -30.0;
  b.s = 2.1;
  b.fov_deg = 90.0;
  p.best.sensors = {a, b};
  const std::string text = progressJson(p);
  EXPECT_EQ(text.find('\n'), std::string::npos);
  const YAML::Node j = YAML::Load(text);
  EXPECT_DOUBLE_EQ(j["best_value"].as<double>(), 7.25);
  EXPECT_DOUBLE_EQ(j["eta_s"].as<double>(), 12.5);
  ASSERT_TRUE(j["best"].IsSequence());
  ASSERT_EQ(j["best"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["best"][0]["s"].as<double>(), 0.4);
  EXPECT_DOUBLE_EQ(j["best"][0]["yaw_deg"].as<double>(), -30.0);
  EXPECT_DOUBLE_EQ(j["best"][1]["fov_deg"].as<double>(), 90.0);
  EXPECT_DOUBLE_EQ(j["best"][1]["range_m"].as<double>(), 20.0);
}

TEST(PlacementMarkers, ChairAloneHasClosedFootprintAndPerimeter) {
  const wheelchair_hw::WheelchairModel model;
  const visualization_msgs::MarkerArray a = placementMarkers(model, {});
  ASSERT_EQ(a.markers.size(), 2u);
  const Marker* footprint = find(a, "footprint", 0);
  ASSERT_NE(footprint, nullptr);
  EXPECT_EQ(footprint->type, Marker::LINE_STRIP);
  EXPECT_EQ(footprint->header.frame_id, "base_link");
  const auto& v = model.footprint.vertices();
  ASSERT_EQ(footprint->points.size(), v.size() + 1);
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_DOUBLE_EQ(footprint->points[i].x, v[i].x);
    EXPECT_DOUBLE_EQ(footprint->points[i].y, v[i].y);
  }
  EXPECT_EQ(footprint->points.back(), footprint->points.front());
  const Marker* perimeter = find(a, "perimeter", 0);
  ASSERT_NE(perimeter, nullptr);
  EXPECT_EQ(perimeter->points.size(), model.perimeter.polygon().vertices().size() + 1);
}

TEST(PlacementMarkers, ArrowAndFanPerSensor) {
  const wheelchair_hw::WheelchairModel model;
  StateSpace::Options o;
  o.sensors = 2;
  const StateSpace space(o, model);
  PlacementState state;
  SensorGene front, left;
  front.s = 0.3;  // front edge, facing forward
  front.yaw_deg = 0.0;
  front.fov_deg = 90.0;
  left.s = 1.2;  // left edge
  left.yaw_deg = 90.0;
  left.fov_deg = 180.0;
  left.range_m = 0.5;  // shorter than the fan: the wedge stops at the range
  state.sensors = {front, left};
  const std::vector<wheelchair_hw::SensorMount> mounts = space.mounts(state, wheelchair_hw::SensorMount());
  ASSERT_EQ(mounts.size(), 2u);
  PlacementMarkerOptions options;
  options.frame_id = "chair";
  const visualization_msgs::MarkerArray a = placementMarkers(model, mounts, options);
  ASSERT_EQ(a.markers.size(), 2u + 2u * 2u);
  for (const Marker& m : a.markers) EXPECT_EQ(m.header.frame_id, "chair");

  for (int i = 0; i < 2; ++i) {
    const wheelchair_hw::SensorMount& mount = mounts[i];
    const Marker* arrow = find(a, "sensor", i);
    ASSERT_NE(arrow, nullptr);
    EXPECT_EQ(arrow->type, Marker::ARROW);
    EXPECT_DOUBLE_EQ(arrow->pose.position.x, mount.x);
    EXPECT_DOUBLE_EQ(arrow->pose.position.y, mount.y);
    EXPECT_NEAR(2.0 * std::atan2(arrow->pose.orientation.z, arrow->pose.orientation.w), mount.yaw, 1e-9);

    const Marker* fan = find(a, "fov", i);
    ASSERT_NE(fan, nullptr);
    EXPECT_EQ(fan->type, Marker::TRIANGLE_LIST);
    EXPECT_LT(fan->color.a, 1.0f);
    ASSERT_GE(fan->points.size(), 3u);
    ASSERT_EQ(fan->points.size() % 3, 0u);
    const double radius = std::min(1.0, mount.max_range);
    double lo = 1e9, hi = -1e9;
    for (std::size_t k = 0; k < fan->points.size(); k += 3) {
      EXPECT_DOUBLE_EQ(fan->points[k].x, mount.x);  // every triangle starts at the mount
      for (std::size_t j = k + 1; j < k + 3; ++j) {
        const double dx = fan->points[j].x - mount.x, dy = fan->points[j].y - mount.y;
        EXPECT_NEAR(std::hypot(dx, dy), radius, 1e-9);
        // Angle relative to the mount's yaw, in (-pi, pi].
        const double rel = std::remainder(std::atan2(dy, dx) - mount.yaw, 2.0 * M_PI);
        lo = std::min(lo, rel);
        hi = std::max(hi, rel);
      }
    }
    EXPECT_NEAR(lo, -0.5 * mount.fov, 1e-9);
    EXPECT_NEAR(hi, 0.5 * mount.fov, 1e-9);
  }
}

}  // namespace
}  // namespace placement_opt
