#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include <sys/stat.h>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/test_scratch_dir.h"
#include "wheelchair_hw/sensor_config.h"
#include "wheelchair_sim/grid_world.h"
#include "wheelchair_hw/map_file.h"
#include "wheelchair_hw/map_picture.h"
#include "wheelchair_sim/simulation_setup.h"

using namespace wheelchair_sim;
using wheelchair_hw::Pose2D;

namespace {
// 10 x 5 m at 0.1 m: free inside, a wall round the edge, an unknown strip at the top-left.
wheelchair_hw::OccupancyGrid room() {
  wheelchair_hw::OccupancyGrid g(100, 50, 0.1, -5.0, -2.5, wheelchair_hw::OccupancyGrid::kFree);
  for (int x = 0; x < 100; ++x) {
    g.set(x, 0, wheelchair_hw::OccupancyGrid::kOccupied);
    g.set(x, 49, wheelchair_hw::OccupancyGrid::kOccupied);
  }
  for (int y = 0; y < 50; ++y) {
    g.set(0, y, wheelchair_hw::OccupancyGrid::kOccupied);
    g.set(99, y, wheelchair_hw::OccupancyGrid::kOccupied);
  }
  for (int x = 1; x < 20; ++x) g.set(x, 45, wheelchair_hw::OccupancyGrid::kUnknown);
  return g;
}

bool same(wheelchair_hw::MapPicture::Colour a, wheelchair_hw::MapPicture::Colour b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

std::string tempDir() { return wheelchair_hw::testing::scratchDir(); }
}  // namespace

TEST(MapPicture, ScalesTheLongerSideToMaxPixels) {
  wheelchair_hw::MapPicture::Options o;
  o.max_pixels = 400;
  const wheelchair_hw::MapPicture up(room(), o);
  EXPECT_EQ(up.width(), 400);
  EXPECT_EQ(up.height(), 200);
  EXPECT_DOUBLE_EQ(up.scale(), 40.0);  // 4 pixels per 0.1 m cell
  o.max_pixels = 50;
  const wheelchair_hw::MapPicture down(room(), o);
  EXPECT_EQ(down.width(), 50);
  EXPECT_EQ(down.height(), 25);
  // Shrunk 2:1, the one-cell walls are still black all round.
  for (int x = 0; x < 50; ++x) {
    EXPECT_TRUE(same(down.pixel(x, 0), {0, 0, 0})) << x;
    EXPECT_TRUE(same(down.pixel(x, 24), {0, 0, 0})) << x;
  }
  EXPECT_TRUE(same(down.pixel(25, 12), {255, 255, 255}));
}

TEST(MapPicture, ShowsFreeOccupiedUnknownWithNorthUp) {
  wheelchair_hw::MapPicture::Options o;
  o.max_pixels = 100;
  const wheelchair_hw::MapPicture p(room(), o);
  EXPECT_TRUE(same(p.pixel(50, 25), {255, 255, 255}));
  EXPECT_TRUE(same(p.pixel(0, 25), {0, 0, 0}));
  // Row 45 of the grid (high y) is near the top of the picture: picture row 49 - 45 = 4.
  const wheelchair_hw::MapPicture::Colour unknown = p.pixel(10, 4);
  EXPECT_EQ(unknown.r, unknown.g);
  EXPECT_GT(unknown.r, 100);
  EXPECT_LT(unknown.r, 255);
  EXPECT_TRUE(same(p.pixel(10, 45), {255, 255, 255}));
  double px, py;
  p.toPixel(-5.0, -2.5, px, py);
  EXPECT_DOUBLE_EQ(px, 0.0);
  EXPECT_DOUBLE_EQ(py, 50.0);
}

TEST(MapPicture, DrawsPathsChairAndFieldOfView) {
  wheelchair_hw::MapPicture::Options o;
  o.max_pixels = 200;  // 20 pixels per metre
  o.line_width = 1;
  o.fov_radius = 1.0;
  wheelchair_hw::MapPicture p(room(), o);
  p.drawPath(std::vector<Pose2D>{{-4.0, 0.0, 0.0}, {4.0, 0.0, 0.0}}, wheelchair_hw::MapPicture::kGroundTruth);
  double px, py;
  p.toPixel(0.0, 0.0, px, py);
  EXPECT_TRUE(same(p.pixel(static_cast<int>(px), static_cast<int>(py)), wheelchair_hw::MapPicture::kGroundTruth));
  // A path far outside the map is clipped, not drawn for ever.
  p.drawPath(std::vector<Pose2D>{{-1e9, 1e9, 0.0}, {1e9, -1e9, 0.0}}, wheelchair_hw::MapPicture::kOdometry);

  const wheelchair_hw::WheelchairModel model;
  const Pose2D chair(2.0, 1.0, M_PI / 2);  // facing +y: up in the picture
  auto sensors = wheelchair_hw::SensorConfig::defaults(model);
  wheelchair_hw::MapPicture q(room(), o);
  q.drawSensors(chair, sensors, wheelchair_hw::MapPicture::kFieldOfView);
  q.drawChair(chair, model.footprint, wheelchair_hw::MapPicture::kChair);
  // In front of the chair (up): tinted by the wedge; behind the sensor (below it, outside the 180 deg): not.
  const Pose2D sensor = chair * sensors[0].pose();
  q.toPixel(sensor.x, sensor.y + 0.5, px, py);
  const wheelchair_hw::MapPicture::Colour ahead = q.pixel(static_cast<int>(px), static_cast<int>(py));
  EXPECT_FALSE(same(ahead, {255, 255, 255}));
  EXPECT_GT(ahead.r, ahead.b);
  q.toPixel(sensor.x + 0.5, sensor.y - 0.9, px, py);
  EXPECT_TRUE(same(q.pixel(static_cast<int>(px), static_cast<int>(py)), {255, 255, 255}));
  // The footprint's back edge, 0.5 m behind base_link.
  q.toPixel(chair.x, chair.y - 0.5, px, py);
  bool chair_drawn = false;
  for (int dy = -1; dy <= 1; ++dy) chair_drawn |= same(q.pixel(static_cast<int>(px), static_cast<int>(py) + dy), wheelchair_hw::MapPicture::kChair);
  EXPECT_TRUE(chair_drawn);

  const std::string path = tempDir() + "/p.png";
  q.write(path);
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

TEST(MapPicture, TintsARectangle) {
  wheelchair_hw::MapPicture::Options o;
  o.max_pixels = 100;  // one pixel per 0.1 m cell
  wheelchair_hw::MapPicture p(room(), o);
  // Cell (50, 25) of the grid, [0.0, 0.1] x [0.0, 0.1] m: picture pixel (50, 24), white until tinted.
  p.tintRect(0.0, 0.0, 0.1, 0.1, {255, 0, 0}, 0.5);
  EXPECT_TRUE(same(p.pixel(50, 24), {255, 128, 128}));
  EXPECT_TRUE(same(p.pixel(51, 24), {255, 255, 255}));
  EXPECT_TRUE(same(p.pixel(50, 23), {255, 255, 255}));
  // Smaller than a pixel: the pixel under its centre. Far outside: nothing, no crash.
  p.tintRect(0.52, 0.52, 0.53, 0.53, {0, 0, 255}, 1.0);
  EXPECT_TRUE(same(p.pixel(55, 19), {0, 0, 255}));
  p.tintRect(1e9, 1e9, 2e9, 2e9, {0, 0, 255}, 1.0);
}

TEST(MapPicture, RejectsBadOptions) {
  wheelchair_hw::MapPicture::Options o;
  o.max_pixels = 0;
  EXPECT_THROW(wheelchair_hw::MapPicture(room(), o), std::invalid_argument);
  EXPECT_THROW(wheelchair_hw::MapPicture{wheelchair_hw::OccupancyGrid()}, std::invalid_argument);
}

TEST(SimulationSetup, StartComesFromOptionCircuitOrWorld) {
  const std::string dir = tempDir();
  wheelchair_hw::OccupancyGrid g = room();
  wheelchair_hw::MapMetadata meta;
  meta.has_start = true;
  meta.start = {-3.0, 0.0, 0.0};
  wheelchair_hw::MapFile::save(g, dir + "/room", &meta);
  SimulationSetup::Options o;
  o.world = dir + "/room.yaml";
  {
    SimulationSetup s(o);
    EXPECT_EQ(s.startSource(), "world");
    EXPECT_DOUBLE_EQ(s.simulation().groundTruth().x, -3.0);
    EXPECT_EQ(s.circuit(), nullptr);
    EXPECT_EQ(s.sensors().size(), 1u);
  }
  o.has_start = true;
  o.start = {1.0, 0.5, 0.25};
  {
    SimulationSetup s(o);
    EXPECT_EQ(s.startSource(), "option");
    EXPECT_DOUBLE_EQ(s.simulation().groundTruth().y, 0.5);
  }
  o.has_start = false;
  const std::string circuit = dir + "/c.yaml";
  std::ofstream(circuit) << "type: back_and_forth\nfrom: [-2.0, 1.0]\nto: [2.0, 1.0]\n";
  o.circuit = circuit;
  {
    SimulationSetup s(o);
    EXPECT_EQ(s.startSource(), "circuit");
    ASSERT_NE(s.circuit(), nullptr);
    EXPECT_DOUBLE_EQ(s.start().x, -2.0);
  }
}

TEST(SimulationSetup, BadInputIsAConfigErrorNamingTheOption) {
  const std::string dir = tempDir();
  wheelchair_hw::OccupancyGrid g = room();
  wheelchair_hw::MapFile::save(g, dir + "/room", nullptr);  // no start
  SimulationSetup::Options o;
  o.world = dir + "/room.yaml";
  o.key_prefix = "~";
  try {
    SimulationSetup s(o);
    FAIL() << "no start pose accepted";
  } catch (const wheelchair_hw::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("~start"), std::string::npos) << e.what();
  }
  o.has_start = true;
  o.start = {0.0, 0.0, 0.0};
  o.noise = "loud";
  try {
    SimulationSetup s(o);
    FAIL() << "bad noise accepted";
  } catch (const wheelchair_hw::ConfigError& e) {
    EXPECT_EQ(e.key(), "~noise");
  }
  o.noise = "none";
  o.start = {-4.95, 0.0, 0.0};  // the chair in the west wall
  EXPECT_THROW(SimulationSetup s(o), wheelchair_hw::ConfigError);
  o.start = {0.0, std::nan(""), 0.0};
  EXPECT_THROW(SimulationSetup s(o), wheelchair_hw::ConfigError);
}
