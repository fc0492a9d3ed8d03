// The hand-made worlds: the description format, its 2D and 3D builds, the
// generated small rooms, and OctomapWorld's handling of bad files.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_sim/grid_world.h"
#include "wheelchair_sim/octomap_world.h"
#include "wheelchair_sim/ray_caster.h"
#include "wheelchair_sim/world_description.h"
#include "wheelchair_sim/world_loader.h"

using wheelchair_hw::ConfigError;
using wheelchair_sim::ObstacleGrid;
using wheelchair_hw::OccupancyGrid;
using wheelchair_sim::OctomapWorld;
using wheelchair_sim::RayCaster;
using wheelchair_sim::WorldDescription;
using wheelchair_sim::WorldLoader;
namespace fs = std::filesystem;

namespace {
// The key path of the ConfigError that parsing `yaml` throws ("" if none).
std::string errorKey(const std::string& yaml) {
  try {
    WorldDescription::parse(yaml, "test.world.yaml");
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "test.world.yaml");
    EXPECT_NE(std::string(e.what()).find("test.world.yaml"), std::string::npos) << e.what();
    return e.key();
  }
  return "";
}

std::string withSolid(const std::string& solid) { return "name: t\nsolids:\n  - " + solid + "\n"; }

// A 4 x 4 m room (interior [-2, 2]^2, walls 1 m tall) holding one table
// centred on the origin: top 1.0 x 0.6 m, upper face at 0.75 m, 4 cm thick,
// 5 cm legs at the corners of [-0.5, 0.5] x [-0.3, 0.3].
WorldDescription roomWithTable() {
  WorldDescription d = WorldDescription::parse(
      "name: table_room\n"
      "solids:\n"
      "  - {type: box, name: s, min: [-2.1, -2.1, 0], max: [2.1, -2.0, 1.0]}\n"
      "  - {type: box, name: n, min: [-2.1, 2.0, 0], max: [2.1, 2.1, 1.0]}\n"
      "  - {type: box, name: w, min: [-2.1, -2.0, 0], max: [-2.0, 2.0, 1.0]}\n"
      "  - {type: box, name: e, min: [2.0, -2.0, 0], max: [2.1, 2.0, 1.0]}\n"
      "  - {type: table, name: table, centre: [0, 0], size: [1.0, 0.6]}\n",
      "table_room.world.yaml");
  return d;
}

std::shared_ptr<OctomapWorld> worldOf(const WorldDescription& d) {
  return std::make_shared<OctomapWorld>(d.name, std::shared_ptr<const octomap::OcTree>(d.octree()));
}

// Cells of `g` whose centres lie inside [x0, x1] x [y0, y1]: how many, and how many occupied.
std::pair<int, int> countCells(const ObstacleGrid& g, double x0, double x1, double y0, double y1) {
  int cells = 0, occupied = 0;
  for (int cy = 0; cy < g.height(); ++cy) {
    for (int cx = 0; cx < g.width(); ++cx) {
      const double x = g.originX() + (cx + 0.5) * g.resolution();
      const double y = g.originY() + (cy + 0.5) * g.resolution();
      if (x < x0 || x > x1 || y < y0 || y > y1) continue;
      ++cells;
      occupied += g.occupied(cx, cy);
    }
  }
  return {cells, occupied};
}

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "test_worlds.XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void useGeneratedWorlds() { ::setenv("WHEELCHAIR_WORLDS", WORLDS_DIR, 1); }
}  // namespace

TEST(WorldDescription, ParseErrorsNameTheKey) {
  const std::string box = "{type: box, name: b, min: [0, 0, 0], max: [1, 1, 1]";
  EXPECT_EQ(errorKey("name: t\ncolour: red\nsolids:\n  - " + box + "}\n"), "colour");
  EXPECT_EQ(errorKey(withSolid(box + ", colour: red}")), "solids[0].colour");
  EXPECT_EQ(errorKey(withSolid("{type: box, name: b, min: [0, 0, .nan], max: [1, 1, 1]}")), "solids[0].min[2]");
  EXPECT_EQ(errorKey(withSolid("{type: box, name: b, min: [0, 0, 0], max: [1, 0, 1]}")), "solids[0].max");
  EXPECT_EQ(errorKey(withSolid("{type: box, name: b, min: [0, 0, -0.1], max: [1, 1, 1]}")), "solids[0].min");
  EXPECT_EQ(errorKey(withSolid("{type: box, name: b, min: [0, 0], max: [1, 1, 1]}")), "solids[0].min");
  EXPECT_EQ(errorKey(withSolid("{type: box, min: [0, 0, 0], max: [1, 1, 1]}")), "solids[0].name");
  EXPECT_EQ(errorKey(withSolid("{type: sofa, name: b}")), "solids[0].type");
  EXPECT_EQ(errorKey(withSolid("{type: table, name: t, centre: [0, 0], size: [1, 0.08]}")), "solids[0].leg_size");
  EXPECT_EQ(errorKey(withSolid("{type: table, name: t, centre: [0, 0], size: [1, 1], height: .inf}")),
            "solids[0].height");
  EXPECT_EQ(errorKey(withSolid("{type: table, name: t, centre: [0, 0], size: [1, 1], top_thickness: 0.8}")),
            "solids[0].top_thickness");
  EXPECT_EQ(errorKey("name: t\nsolids:\n  - " + box + "}\n  - " + box + "}\n"), "solids[1].name");
  EXPECT_EQ(errorKey("name: t\nstart: [1, 2]\nsolids:\n  - " + box + "}\n"), "start");
  EXPECT_EQ(errorKey("name: a/b\nsolids:\n  - " + box + "}\n"), "name");
  EXPECT_EQ(errorKey("name: t\nresolution: 0\nsolids:\n  - " + box + "}\n"), "resolution");
  EXPECT_EQ(errorKey("name: t\nsolids: []\n"), "solids");
  EXPECT_EQ(errorKey("name: t\n"), "solids");
}

TEST(WorldDescription, TableExpandsIntoTopAndFourLegs) {
  const WorldDescription d = WorldDescription::parse(
      withSolid("{type: table, name: desk, centre: [1.0, 2.0], size: [1.2, 0.6]}"), "t.world.yaml");
  EXPECT_DOUBLE_EQ(d.resolution, 0.05);
  EXPECT_FALSE(d.has_start);
  ASSERT_EQ(d.boxes.size(), 5u);
  const WorldDescription::Box& top = d.boxes[0];
  EXPECT_EQ(top.name, "desk.top");
  EXPECT_NEAR(top.min[0], 0.4, 1e-12);
  EXPECT_NEAR(top.max[1], 2.3, 1e-12);
  EXPECT_NEAR(top.min[2], 0.71, 1e-12);
  EXPECT_NEAR(top.max[2], 0.75, 1e-12);
  for (int i = 1; i < 5; ++i) {
    const WorldDescription::Box& leg = d.boxes[i];
    EXPECT_NEAR(leg.max[0] - leg.min[0], 0.05, 1e-12);
    EXPECT_NEAR(leg.max[1] - leg.min[1], 0.05, 1e-12);
    EXPECT_EQ(leg.min[2], 0.0);
    EXPECT_NEAR(leg.max[2], 0.71, 1e-12);
  }
  // The last leg sits in the top's far corner.
  EXPECT_NEAR(d.boxes[4].max[0], 1.6, 1e-12);
  EXPECT_NEAR(d.boxes[4].max[1], 2.3, 1e-12);
}

TEST(WorldDescription, TableTopIsInvisibleToALowLidarExceptItsLegs) {
  const auto world = worldOf(roomWithTable());
  const ObstacleGrid& low = world->sliceAt(0.3);
  const ObstacleGrid& high = world->sliceAt(0.74);
  // Under the top: 20 x 12 cells, of which only the four leg cells are seen at 0.3 m.
  const auto low_count = countCells(low, -0.5, 0.5, -0.3, 0.3);
  const auto high_count = countCells(high, -0.5, 0.5, -0.3, 0.3);
  EXPECT_EQ(low_count.first, 240);
  EXPECT_EQ(low_count.second, 4);
  EXPECT_EQ(high_count.second, 240);
  for (const double x : {-0.475, 0.475}) {
    for (const double y : {-0.275, 0.275}) {
      EXPECT_TRUE(low.occupiedAt(x, y)) << x << ", " << y;
    }
  }
  EXPECT_FALSE(low.occupiedAt(0.0, 0.0));
  EXPECT_FALSE(low.occupiedAt(-0.425, -0.275));  // just beside a leg

  // A beam along y = 0 passes between the legs at 0.3 m and hits the top at 0.74 m.
  EXPECT_NEAR(RayCaster(low).cast(-1.5, 0.0, 0.0, 10.0), 3.5, 1e-9);   // the east wall at x = 2
  EXPECT_NEAR(RayCaster(high).cast(-1.5, 0.0, 0.0, 10.0), 1.0, 1e-9);  // the top's edge at x = -0.5
  // A beam at y = -0.275 meets the first leg at both heights.
  EXPECT_NEAR(RayCaster(low).cast(-1.5, -0.275, 0.0, 10.0), 1.0, 1e-9);
}

TEST(WorldDescription, CollisionGridOfATallChairHoldsTheTableTop) {
  const auto world = worldOf(roomWithTable());
  EXPECT_EQ(countCells(world->collisionGrid(1.2), -0.5, 0.5, -0.3, 0.3).second, 240);
  // A 0.5 m robot only meets the legs.
  EXPECT_EQ(countCells(world->collisionGrid(0.5), -0.5, 0.5, -0.3, 0.3).second, 4);
}

TEST(WorldDescription, TwoDimensionalMapCountsSolidsBelowItsHeight) {
  const WorldDescription d = roomWithTable();
  const wheelchair_hw::OccupancyGrid high = d.occupancyGrid(1.0);
  const wheelchair_hw::OccupancyGrid low = d.occupancyGrid(0.5);
  EXPECT_EQ(high.width(), 84);
  EXPECT_EQ(high.height(), 84);
  EXPECT_NEAR(high.originX(), -2.1, 1e-9);
  int cx = 0, cy = 0;
  ASSERT_TRUE(high.cellOf(0.0, 0.0, cx, cy));
  EXPECT_EQ(high.at(cx, cy), wheelchair_hw::OccupancyGrid::kOccupied);
  EXPECT_EQ(low.at(cx, cy), wheelchair_hw::OccupancyGrid::kFree);
  ASSERT_TRUE(low.cellOf(0.475, 0.275, cx, cy));
  EXPECT_EQ(low.at(cx, cy), wheelchair_hw::OccupancyGrid::kOccupied);
  // Nothing is unknown inside the bounds.
  for (const int8_t v : high.cells()) EXPECT_NE(v, wheelchair_hw::OccupancyGrid::kUnknown);
}

TEST(WorldDescription, OctomapIsCompleteAndRoundTrips) {
  WorldDescription d = roomWithTable();
  d.has_start = true;
  d.start = {1.0, -0.5, 0.25};
  const auto tree = d.octree();
  // Every voxel of the 4.2 x 4.2 x 1.0 m bounds is known: free or occupied.
  int unknown = 0;
  for (double z = 0.025; z < 1.0; z += 0.1) {
    for (double x = -2.075; x < 2.1; x += 0.1) {
      for (double y = -2.075; y < 2.1; y += 0.1) unknown += tree->search(x, y, z) == nullptr;
    }
  }
  EXPECT_EQ(unknown, 0);
  EXPECT_TRUE(tree->isNodeOccupied(tree->search(0.0, 0.0, 0.725)));
  EXPECT_FALSE(tree->isNodeOccupied(tree->search(0.0, 0.0, 0.675)));
  EXPECT_EQ(tree->search(0.0, 0.0, 1.025), nullptr);  // above the bounds

  TempDir dir;
  const std::string path = dir.file("table_room.bt");
  d.writeOctomap(*tree, path);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);  // no temporary left
  const std::string text = readText(path);
  EXPECT_EQ(text.rfind("# Octomap OcTree binary file\n", 0), 0u);
  EXPECT_NE(text.find("\n# wheelchair_sim start: 1 -0.5 0.25\n"), std::string::npos);

  const auto loaded = OctomapWorld::load(path);
  EXPECT_EQ(loaded->name(), "table_room");
  const auto original = worldOf(d);
  for (const double z : {0.3, 0.74, 0.9}) {
    EXPECT_EQ(loaded->sliceAt(z).occupiedCells(), original->sliceAt(z).occupiedCells()) << "z = " << z;
  }
}

TEST(SmallRoom, GeneratedMapIsTheTwentyByEightRoom) {
  useGeneratedWorlds();
  const auto world = WorldLoader::load("small_room");
  EXPECT_EQ(WorldLoader::resolve("small_room"), std::string(WORLDS_DIR) + "/small_room.yaml");
  EXPECT_EQ(world->name(), "small_room");
  const wheelchair_hw::OccupancyGrid& map = world->referenceMap();
  const double res = map.resolution();
  EXPECT_DOUBLE_EQ(res, 0.05);
  // 20 x 8 m inside, 0.1 m walls outside it.
  EXPECT_NEAR(map.width() * res, 20.2, 1e-9);
  EXPECT_NEAR(map.height() * res, 8.2, 1e-9);
  EXPECT_NEAR(map.originX(), -10.1, 1e-9);
  EXPECT_NEAR(map.originY(), -4.1, 1e-9);
  int free_cells = 0;
  for (int cy = 0; cy < map.height(); ++cy) {
    for (int cx = 0; cx < map.width(); ++cx) {
      const bool inside = std::fabs(map.centreX(cx)) < 10.0 && std::fabs(map.centreY(cy)) < 4.0;
      EXPECT_EQ(map.at(cx, cy), inside ? wheelchair_hw::OccupancyGrid::kFree : wheelchair_hw::OccupancyGrid::kOccupied) << cx << ", " << cy;
      free_cells += map.at(cx, cy) == wheelchair_hw::OccupancyGrid::kFree;
    }
  }
  EXPECT_EQ(free_cells, 400 * 160);

  const RayCaster caster(world->sliceAt(0.24));
  EXPECT_NEAR(caster.cast(0.0, 0.0, 0.0, 30.0), 10.0, res);
  EXPECT_NEAR(caster.cast(0.0, 0.0, M_PI, 30.0), 10.0, res);
  EXPECT_NEAR(caster.cast(0.0, 0.0, M_PI / 2, 30.0), 4.0, res);
  EXPECT_NEAR(caster.cast(0.0, 0.0, -M_PI / 2, 30.0), 4.0, res);
  EXPECT_NEAR(caster.cast(0.0, 0.0, std::atan2(4.0, 10.0) - 0.01, 30.0),
              10.0 / std::cos(std::atan2(4.0, 10.0) - 0.01), res);

  wheelchair_hw::Pose2D start;
  ASSERT_TRUE(world->defaultStart(start));
  EXPECT_DOUBLE_EQ(start.x, -6.0);
  EXPECT_DOUBLE_EQ(start.y, 0.0);
  EXPECT_DOUBLE_EQ(start.theta, 0.0);
}

TEST(SmallRoom, FurnishedRoomLoadsAsOctomapWithAFreeCorridor) {
  useGeneratedWorlds();
  EXPECT_FALSE(fs::exists(std::string(WORLDS_DIR) + "/small_room_3d.yaml"));
  const auto world = WorldLoader::load("small_room_3d");
  ASSERT_NE(dynamic_cast<OctomapWorld*>(world.get()), nullptr);
  EXPECT_EQ(world->name(), "small_room_3d");
  // The start pose travels in the .bt header.
  wheelchair_hw::Pose2D start;
  ASSERT_TRUE(world->defaultStart(start));
  EXPECT_DOUBLE_EQ(start.x, -6.0);
  EXPECT_DOUBLE_EQ(start.y, 0.0);

  // The circuit's corridor is free for the 1.2 m chair, at every height.
  const ObstacleGrid& collision = world->collisionGrid(1.2);
  const auto corridor = countCells(collision, -7.5, 7.5, -1.3, 1.3);
  EXPECT_EQ(corridor.first, 300 * 52);
  EXPECT_EQ(corridor.second, 0);
  EXPECT_GE(collision.clearance(-6.0, 0.0), 1.3);
  EXPECT_GE(collision.clearance(6.0, 0.0), 1.3);

  // The sensor's height matters: from the middle of the room looking east a
  // low LiDAR sees the 1 m end cabinet, a high one the wall behind it; looking
  // north a low one sees the 0.9 m sideboard.
  EXPECT_NEAR(RayCaster(world->sliceAt(0.3)).cast(0.0, 0.0, 0.0, 30.0), 9.5, 0.05);
  EXPECT_NEAR(RayCaster(world->sliceAt(1.2)).cast(0.0, 0.0, 0.0, 30.0), 10.0, 0.05);
  EXPECT_NEAR(RayCaster(world->sliceAt(0.3)).cast(0.0, 0.0, M_PI / 2, 30.0), 3.55, 0.05);
  EXPECT_NEAR(RayCaster(world->sliceAt(1.2)).cast(0.0, 0.0, M_PI / 2, 30.0), 4.0, 0.05);
  // The 0.45 m bench shows at 0.3 m, not at 0.5 m.
  EXPECT_TRUE(world->sliceAt(0.3).occupiedAt(1.5, 1.8));
  EXPECT_FALSE(world->sliceAt(0.5).occupiedAt(1.5, 1.8));
  // The wall cupboard (1.0 to 1.6 m) hangs over free floor.
  EXPECT_FALSE(world->sliceAt(0.3).occupiedAt(7.0, 3.8));
  EXPECT_TRUE(world->sliceAt(1.2).occupiedAt(7.0, 3.8));
}

TEST(OctomapWorld, BadFilesAreConfigErrorsNamingTheFile) {
  TempDir dir;
  const std::string generated = readText(std::string(WORLDS_DIR) + "/small_room_3d.bt");
  ASSERT_GT(generated.size(), 1000u);
  const std::size_t data = generated.find("\ndata\n") + 6;
  ASSERT_GT(data, 6u);

  std::vector<std::pair<std::string, std::string>> cases = {
      {"text.bt", "hello, I am not an OctoMap\n"},
      {"truncated.bt", generated.substr(0, generated.size() / 2)},
      {"header_only.bt", generated.substr(0, data)},
      {"cut_header.bt", generated.substr(0, data / 2)},
      // Every child "has children", forever: OctoMap's own reader would recurse until the stack ran out.
      {"too_deep.bt", generated.substr(0, data) + std::string(1 << 20, '\xff')},
  };
  for (const auto& c : cases) writeText(dir.file(c.first), c.second);
  cases.emplace_back("missing.bt", "");
  for (const auto& c : cases) {
    const std::string path = dir.file(c.first);
    try {
      OctomapWorld::load(path);
      ADD_FAILURE() << c.first << " loaded";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST(MakeWorld, BadDescriptionExitsTwoAndWritesNothing) {
  TempDir dir, out;
  const std::string bad = dir.file("bad.world.yaml");
  writeText(bad, "name: bad\nsolids:\n  - {type: box, name: b, min: [0, 0, 0], max: [1, .nan, 1]}\n");
  const std::string err = dir.file("stderr.txt");
  const std::string command =
      std::string(MAKE_WORLD) + " --description " + bad + " --out-dir " + out.path() + " --2d --3d 2>" + err;
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string message = readText(err);
  EXPECT_NE(message.find(bad), std::string::npos) << message;
  EXPECT_NE(message.find("solids[0].max[1]"), std::string::npos) << message;
  EXPECT_TRUE(fs::is_empty(out.path()));

  // A good one writes exactly the files asked for.
  const std::string good = dir.file("good.world.yaml");
  writeText(good, "name: good\nsolids:\n  - {type: box, name: b, min: [0, 0, 0], max: [1, 1, 1]}\n");
  const std::string ok = std::string(MAKE_WORLD) + " --description " + good + " --out-dir " + out.path() +
                         " --3d > /dev/null 2>&1";
  EXPECT_EQ(std::system(ok.c_str()), 0);
  EXPECT_TRUE(fs::exists(out.file("good.bt")));
  EXPECT_FALSE(fs::exists(out.file("good.yaml")));
  EXPECT_EQ(std::distance(fs::directory_iterator(out.path()), fs::directory_iterator()), 1);
}

TEST(SmallRoom, CommittedDescriptionsMatchTheBrief) {
  const auto room = WorldDescription::load(std::string(WORLD_DESCRIPTIONS_DIR) + "/small_room.world.yaml");
  const auto furnished = WorldDescription::load(std::string(WORLD_DESCRIPTIONS_DIR) + "/small_room_3d.world.yaml");
  EXPECT_EQ(room.name, "small_room");
  EXPECT_EQ(furnished.name, "small_room_3d");
  for (const auto* d : {&room, &furnished}) {
    const auto b = d->bounds();
    EXPECT_NEAR(b.min[0], -10.1, 1e-9);
    EXPECT_NEAR(b.max[0], 10.1, 1e-9);
    EXPECT_NEAR(b.min[1], -4.1, 1e-9);
    EXPECT_NEAR(b.max[1], 4.1, 1e-9);
    EXPECT_NEAR(b.max[2], 2.5, 1e-9);
    ASSERT_TRUE(d->has_start);
    EXPECT_EQ(d->start.x, -6.0);
    EXPECT_EQ(d->start.y, 0.0);
    EXPECT_EQ(d->start.theta, 0.0);
  }
  // No furniture reaches into the driving corridor.
  for (const auto& box : furnished.boxes) {
    const bool overlaps = box.max[0] > -7.5 && box.min[0] < 7.5 && box.max[1] > -1.3 && box.min[1] < 1.3;
    EXPECT_FALSE(overlaps) << box.name;
  }
}
