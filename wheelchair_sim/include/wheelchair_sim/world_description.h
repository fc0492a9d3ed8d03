#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/occupancy_grid.h"

namespace octomap {
class OcTree;
}

namespace wheelchair_sim {

// A hand-made world as text: named axis-aligned solids standing on a flat
// floor at z = 0 (metres, REP-103 axes). The YAML form ("*.world.yaml"):
//
//   name: small_room           # names the output files: <name>.yaml/.pgm, <name>.bt
//   resolution: 0.05           # m per map cell and voxel edge (default 0.05)
//   start: [-6.0, 0.0, 0.0]    # optional x, y, yaw where circuits begin
//   solids:
//     - {type: box, name: wall_north, min: [-10.1, 4.0, 0.0], max: [10.1, 4.1, 2.5]}
//     - {type: table, name: desk, centre: [3.0, -3.3], size: [1.4, 0.7],
//        height: 0.75, top_thickness: 0.04, leg_size: 0.05}  # last three optional
//
// A table becomes five boxes: a top slab whose upper face is at `height` and
// four square legs under its corners. A map cell or voxel is occupied when a
// solid overlaps it (so thin parts never vanish); faces on multiples of the
// resolution give exact shapes.
struct WorldDescription {
  struct Box {
    std::string name;
    std::array<double, 3> min{{0.0, 0.0, 0.0}};
    std::array<double, 3> max{{0.0, 0.0, 0.0}};
  };

  struct Table {
    std::string name;
    double centre_x = 0.0;
    double centre_y = 0.0;
    double size_x = 1.2;
    double size_y = 0.8;
    double height = 0.75;         // upper face of the top above the floor
    double top_thickness = 0.04;
    double leg_size = 0.05;       // legs are square, flush with the top's corners
  };

  // The height up to which solids mark a 2D map by default: the same as
  // OctomapWorld::referenceMap().
  static constexpr double kDefaultMapHeight = 2.0;

  std::string name;
  double resolution = 0.05;
  bool has_start = false;
  wheelchair_hw::Pose2D start;
  std::vector<Box> boxes;  // tables already expanded into their five boxes

  // Throw wheelchair_hw::ConfigError naming the file and the key path
  // (unknown keys, non-finite numbers, min >= max, a solid below the floor...).
  static WorldDescription load(const std::string& path);
  static WorldDescription parse(const std::string& yaml_text, const std::string& file);

  // Appends the top and the four legs of `table` to `boxes`.
  void addTable(const Table& table);

  // The smallest box of whole cells/voxels holding every solid, from the
  // floor (z = 0) up. Requires at least one box.
  Box bounds() const;

  // The 2D map: inside bounds(), a cell is occupied when a solid overlaps it
  // anywhere between the floor and max_height, free otherwise.
  wheelchair_hw::OccupancyGrid occupancyGrid(double max_height = kDefaultMapHeight) const;
  // The 3D map at `resolution`: occupied voxels for the solids, free voxels
  // for the rest of bounds(), so nothing inside the world is unknown.
  std::unique_ptr<octomap::OcTree> octree() const;

  // Writes "<base_path>.yaml" and "<base_path>.pgm" (with the start, if any).
  void writeMap(const wheelchair_hw::OccupancyGrid& grid, const std::string& base_path) const;
  // Writes a binary OctoMap (.bt) atomically (temporary file, then rename).
  // The header carries the start as a comment line "# wheelchair_sim start: x y yaw".
  void writeOctomap(const octomap::OcTree& tree, const std::string& path) const;
};

}  // namespace wheelchair_sim
