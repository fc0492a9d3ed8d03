// What a pose shows the LiDARs of the unknown, on hand-made maps.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "wheelchair_nav/view_gain.h"

namespace wheelchair_nav {
namespace {

using wheelchair_hw::OccupancyGrid;

// 10 x 10 m, all unknown but a known free strip 1 m wide along x = 0..1.
OccupancyGrid unknownBeyondAStrip() {
  OccupancyGrid map(200, 200, 0.05, -5.0, -5.0, OccupancyGrid::kUnknown);
  for (int x = 100; x < 120; ++x) {
    for (int y = 0; y < 200; ++y) map.set(x, y, OccupancyGrid::kFree);
  }
  return map;
}

TEST(ViewGain, AHalfDiscOfUnknownInFrontOfTheSensor) {
  const OccupancyGrid map = unknownBeyondAStrip();
  ViewGain::Options o;
  o.max_range_m = 3.0;
  wheelchair_hw::SensorMount front;  // 180 degrees, at base_link
  o.sensors = {front};
  const ViewGain gain(o);
  // At the strip's west edge facing west: all unknown ahead, out to 3 m.
  const double area = gain.unknownArea(map, {0.0, 0.0, M_PI});
  EXPECT_NEAR(area, 0.5 * M_PI * 3.0 * 3.0, 0.05 * 0.5 * M_PI * 9.0);
  // Facing east from the same spot: the strip first (1 m known), then unknown.
  const double east = gain.unknownArea(map, {0.0, 0.0, 0.0});
  EXPECT_GT(east, 0.0);
  EXPECT_LT(east, area);
  // Each cell counts once, whatever the beams' density.
  ViewGain::Options dense = o;
  dense.beam_step_rad = 0.002;
  EXPECT_NEAR(ViewGain(dense).unknownArea(map, {0.0, 0.0, M_PI}), area, 0.03 * area);
}

TEST(ViewGain, AWallStopsTheBeams) {
  OccupancyGrid map = unknownBeyondAStrip();
  for (int y = 0; y < 200; ++y) map.set(100, y, OccupancyGrid::kOccupied);  // the strip's west edge
  const ViewGain gain;
  EXPECT_EQ(gain.unknownArea(map, {0.5, 0.0, M_PI}), 0.0);
}

TEST(ViewGain, AFrontLidarDoesNotSeeBehindTheChair) {
  // Known free east of x = 0, unknown west of it.
  OccupancyGrid map(200, 200, 0.05, -5.0, -5.0, OccupancyGrid::kUnknown);
  for (int x = 100; x < 200; ++x) {
    for (int y = 0; y < 200; ++y) map.set(x, y, OccupancyGrid::kFree);
  }
  const ViewGain gain;  // one 180 degree LiDAR at base_link, counting out to 6 m
  EXPECT_EQ(gain.unknownArea(map, {2.0, 0.0, 0.0}), 0.0);
  EXPECT_GT(gain.unknownArea(map, {2.0, 0.0, M_PI}), 5.0);
  // Its mount turned backwards, the same LiDAR sees the unknown behind the chair.
  ViewGain::Options o;
  wheelchair_hw::SensorMount rear;
  rear.yaw = M_PI;
  o.sensors = {rear};
  EXPECT_NEAR(ViewGain(o).unknownArea(map, {2.0, 0.0, 0.0}), gain.unknownArea(map, {2.0, 0.0, M_PI}), 1e-9);
}

TEST(ViewGain, AScanGivesItsSensorCentredOnTheMiddleBeam) {
  wheelchair_hw::Scan scan;
  scan.mount.x = 0.5;
  scan.mount.yaw = 0.2;  // the mount (tf)
  scan.mount.fov = M_PI / 2;
  // Beams from 0 to 90 degrees of the mount: the view looks 45 degrees to its left.
  scan.angle_min = 0.0;
  scan.angle_increment = (M_PI / 2) / 90;
  scan.ranges.assign(91, 1.0f);
  wheelchair_hw::SensorMount m = ViewGain::sensorOf(scan);
  EXPECT_NEAR(m.yaw, 0.2 + M_PI / 4, 1e-9);
  EXPECT_DOUBLE_EQ(m.x, 0.5);
  EXPECT_DOUBLE_EQ(m.fov, M_PI / 2);
  // Clockwise beams from 90 to 0 degrees: the same view.
  scan.angle_min = M_PI / 2;
  scan.angle_increment = -scan.angle_increment;
  EXPECT_NEAR(ViewGain::sensorOf(scan).yaw, 0.2 + M_PI / 4, 1e-9);
  // A symmetric scan keeps the mount's yaw, and a full circle keeps it too.
  scan.angle_min = -M_PI / 4;
  scan.angle_increment = -scan.angle_increment;
  EXPECT_NEAR(ViewGain::sensorOf(scan).yaw, 0.2, 1e-9);
  scan.mount.fov = 2 * M_PI;
  scan.angle_min = 1.0;
  EXPECT_DOUBLE_EQ(ViewGain::sensorOf(scan).yaw, 0.2);
}

TEST(ViewGain, BadOptionsAreNamed) {
  ViewGain::Options o;
  o.max_range_m = 0.0;
  try {
    ViewGain gain(o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_range_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace wheelchair_nav
