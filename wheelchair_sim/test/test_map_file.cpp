#include <gtest/gtest.h>

#include <fstream>

#include "wheelchair_hw/test_scratch_dir.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/gray_image.h"
#include "wheelchair_sim/grid_world.h"
#include "wheelchair_hw/map_file.h"
#include "wheelchair_sim/world_loader.h"

using namespace wheelchair_sim;
using wheelchair_hw::ConfigError;

namespace {
const std::string& tempDir() { return wheelchair_hw::testing::scratchRoot(); }

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// Expects loading to fail with a message containing every fragment.
void expectLoadError(const std::string& yaml_path, std::initializer_list<const char*> fragments) {
  try {
    wheelchair_hw::MapFile::load(yaml_path);
    FAIL() << "no error loading " << yaml_path;
  } catch (const ConfigError& e) {
    for (const char* f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(MapFile, LoadsMapServerTrinaryPgm) {
  // 3 x 2 image, top row: black (occupied), mid grey (unknown), white (free).
  const std::string dir = tempDir();
  std::string pgm = "P5\n# comment\n3 2\n255\n";
  const unsigned char px[] = {0, 205, 254, 254, 254, 0};
  pgm.append(reinterpret_cast<const char*>(px), 6);
  writeText(dir + "/m.pgm", pgm);
  writeText(dir + "/m.yaml",
            "image: m.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\nstart: [0.5, 2.5, 1.0]\n");
  wheelchair_hw::MapMetadata meta;
  const wheelchair_hw::OccupancyGrid g = wheelchair_hw::MapFile::load(dir + "/m.yaml", &meta);
  ASSERT_EQ(g.width(), 3);
  ASSERT_EQ(g.height(), 2);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.5);
  EXPECT_DOUBLE_EQ(g.originX(), -1.0);
  // Image top row is the grid's highest row.
  EXPECT_EQ(g.at(0, 1), wheelchair_hw::OccupancyGrid::kOccupied);
  EXPECT_EQ(g.at(1, 1), wheelchair_hw::OccupancyGrid::kUnknown);
  EXPECT_EQ(g.at(2, 1), wheelchair_hw::OccupancyGrid::kFree);
  EXPECT_EQ(g.at(2, 0), wheelchair_hw::OccupancyGrid::kOccupied);
  EXPECT_TRUE(meta.has_start);
  EXPECT_DOUBLE_EQ(meta.start.theta, 1.0);

  // Negated, the same picture swaps free and occupied.
  writeText(dir + "/n.yaml", "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 1\n");
  const wheelchair_hw::OccupancyGrid n = wheelchair_hw::MapFile::load(dir + "/n.yaml");
  EXPECT_EQ(n.at(0, 1), wheelchair_hw::OccupancyGrid::kFree);
  EXPECT_EQ(n.at(2, 1), wheelchair_hw::OccupancyGrid::kOccupied);
}

TEST(MapFile, AsciiPgmAndPngRoundTrip) {
  const std::string dir = tempDir();
  writeText(dir + "/a.pgm", "P2\n2 2\n15\n0 15\n15 0\n");
  const wheelchair_hw::GrayImage a = wheelchair_hw::ImageFile::read(dir + "/a.pgm");
  ASSERT_EQ(a.pixels.size(), 4u);
  EXPECT_EQ(a.pixels[0], 0);
  EXPECT_EQ(a.pixels[1], 255);

  std::vector<uint8_t> rgb = {0, 0, 0, 255, 255, 255, 255, 255, 255, 0, 0, 0};
  wheelchair_hw::ImageFile::writeRgbPng(2, 2, rgb, dir + "/p.png");
  const wheelchair_hw::GrayImage p = wheelchair_hw::ImageFile::read(dir + "/p.png");
  ASSERT_EQ(p.width, 2);
  EXPECT_EQ(p.pixels[0], 0);
  EXPECT_EQ(p.pixels[1], 255);
}

TEST(MapFile, SaveThenLoadKeepsTheGrid) {
  const std::string dir = tempDir();
  wheelchair_hw::OccupancyGrid g(4, 3, 0.05, 1.5, -2.25, wheelchair_hw::OccupancyGrid::kFree);
  g.set(0, 0, wheelchair_hw::OccupancyGrid::kOccupied);
  g.set(3, 2, wheelchair_hw::OccupancyGrid::kUnknown);
  wheelchair_hw::MapFile::save(g, dir + "/saved");
  const wheelchair_hw::OccupancyGrid back = wheelchair_hw::MapFile::load(dir + "/saved.yaml");
  ASSERT_EQ(back.width(), 4);
  EXPECT_DOUBLE_EQ(back.originY(), -2.25);
  EXPECT_EQ(back.cells(), g.cells());
}

TEST(MapFile, BadInputNamesFileKeyOrOffset) {
  const std::string dir = tempDir();
  writeText(dir + "/ok.pgm", "P5\n2 2\n255\nabcd");
  writeText(dir + "/trunc.pgm", "P5\n4 4\n255\nab");
  writeText(dir + "/notimg.pgm", "hello");
  writeText(dir + "/b1.yaml", "image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\ncolour: red\n");
  expectLoadError(dir + "/b1.yaml", {"b1.yaml", "colour", "unknown key"});
  writeText(dir + "/b2.yaml", "image: ok.pgm\nresolution: -1\norigin: [0, 0, 0]\n");
  expectLoadError(dir + "/b2.yaml", {"b2.yaml", "resolution"});
  writeText(dir + "/b3.yaml", "image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  expectLoadError(dir + "/b3.yaml", {"missing.pgm", "cannot open"});
  writeText(dir + "/b4.yaml", "image: trunc.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  expectLoadError(dir + "/b4.yaml", {"trunc.pgm", "byte 13", "truncated"});
  writeText(dir + "/b5.yaml", "image: notimg.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  expectLoadError(dir + "/b5.yaml", {"notimg.pgm", "byte 0"});
  writeText(dir + "/b6.yaml", "image: ok.pgm\nresolution: 0.05\norigin: [0, 0]\n");
  expectLoadError(dir + "/b6.yaml", {"b6.yaml", "origin"});
  writeText(dir + "/b7.yaml", "image: ok.pgm\nresolution: 0.05\n");
  expectLoadError(dir + "/b7.yaml", {"b7.yaml", "origin", "missing"});
  writeText(dir + "/b8.yaml", "image: ok.pgm\nresolution: [0.05\n");
  expectLoadError(dir + "/b8.yaml", {"b8.yaml", "line"});
  expectLoadError(dir + "/nothere.yaml", {"nothere.yaml", "cannot open"});
}

TEST(WorldLoader, ResolvesPathsAndReportsUnknownNames) {
  const std::string dir = tempDir();
  writeText(dir + "/w.pgm", "P5\n2 2\n255\nabcd");
  writeText(dir + "/w.yaml", "image: w.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  EXPECT_EQ(WorldLoader::resolve(dir + "/w.yaml"), dir + "/w.yaml");
  setenv("WHEELCHAIR_WORLDS", dir.c_str(), 1);
  EXPECT_EQ(WorldLoader::resolve("w"), dir + "/w.yaml");
  auto world = WorldLoader::load("w");
  EXPECT_EQ(world->name(), "w");
  EXPECT_THROW(WorldLoader::resolve("no_such_world"), ConfigError);
  EXPECT_THROW(WorldLoader::resolve(dir + "/no_such.yaml"), ConfigError);
  unsetenv("WHEELCHAIR_WORLDS");
}
