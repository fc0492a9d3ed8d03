// make_world --description FILE.world.yaml --out-dir DIR [--2d] [--3d] [--map-height H]
// Builds a hand-made world from its text description: --2d writes the
// map_server map DIR/<name>.yaml + .pgm, --3d the OctoMap DIR/<name>.bt.
// Everything is built in memory before anything is written, and each file is
// written atomically, so bad input leaves DIR untouched (exit status 2).
#include <octomap/OcTree.h>
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_sim/world_description.h"

namespace {
const char* const kUsage =
    "usage: make_world --description FILE.world.yaml --out-dir DIR [--2d] [--3d] [--map-height H]\n"
    "  --2d            write DIR/<name>.yaml and DIR/<name>.pgm (map_server map)\n"
    "  --3d            write DIR/<name>.bt (binary OctoMap)\n"
    "  --map-height H  solids below H (m) mark the 2D map (default 2.0)\n";

int usageError(const std::string& what) {
  std::cerr << "make_world: " << what << "\n" << kUsage;
  return 2;
}

bool isDirectory(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
}  // namespace

int main(int argc, char** argv) {
  std::string description_file, out_dir;
  bool want_2d = false, want_3d = false;
  double map_height = wheelchair_sim::WorldDescription::kDefaultMapHeight;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--description" || arg == "--out-dir" || arg == "--map-height") && i + 1 < argc) {
      const std::string value = argv[++i];
      if (arg == "--description") {
        description_file = value;
      } else if (arg == "--out-dir") {
        out_dir = value;
      } else {
        char* end = nullptr;
        map_height = std::strtod(value.c_str(), &end);
        if (end == value.c_str() || *end != '\0' || !(map_height > 0.0) || !std::isfinite(map_height)) {
          return usageError("--map-height needs a height > 0 in metres, got '" + value + "'");
        }
      }
    } else if (arg == "--2d") {
      want_2d = true;
    } else if (arg == "--3d") {
      want_3d = true;
    } else if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    } else {
      return usageError("unknown or incomplete argument '" + arg + "'");
    }
  }
  if (description_file.empty() || out_dir.empty()) return usageError("--description and --out-dir are required");
  if (!want_2d && !want_3d) return usageError("give --2d, --3d or both");

  try {
    const auto t0 = std::chrono::steady_clock::now();
    const auto world = wheelchair_sim::WorldDescription::load(description_file);
    if (!isDirectory(out_dir)) throw wheelchair_hw::ConfigError(out_dir, "--out-dir", "no such directory");
    wheelchair_hw::OccupancyGrid grid;
    std::unique_ptr<octomap::OcTree> tree;
    if (want_2d) grid = world.occupancyGrid(map_height);
    if (want_3d) tree = world.octree();

    const std::string base = out_dir + "/" + world.name;
    if (want_2d) world.writeMap(grid, base);
    if (want_3d) world.writeOctomap(*tree, base + ".bt");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "make_world: " << world.name << " from " << description_file << ":";
    if (want_2d) std::cout << " " << base << ".yaml (" << grid.width() << " x " << grid.height() << " cells)";
    if (want_3d) std::cout << " " << base << ".bt (" << tree->size() << " nodes)";
    std::cout << " in " << seconds << " s\n";
  } catch (const std::exception& e) {
    std::cerr << "make_world: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
