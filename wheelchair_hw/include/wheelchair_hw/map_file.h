#pragma once

#include <string>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/occupancy_grid.h"

namespace wheelchair_hw {

// The fields of a map_server map YAML.
struct MapMetadata {
  std::string image;  // as written in the YAML (relative to the YAML's folder)
  double resolution = 0.05;
  double origin_x = 0.0;
  double origin_y = 0.0;
  double origin_yaw = 0.0;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";
  // Optional project extension: where a circuit without its own start begins.
  bool has_start = false;
  wheelchair_hw::Pose2D start;
};

// Loads and saves map_server maps (YAML + PGM/PNG image).
class MapFile {
 public:
  // Throws wheelchair_hw::ConfigError naming the file and key on bad input.
  static OccupancyGrid load(const std::string& yaml_path, MapMetadata* metadata = nullptr);
  // Writes "<base>.yaml" and "<base>.pgm" (map_saver's trinary format), each atomically.
  static void save(const OccupancyGrid& grid, const std::string& base_path,
                   const MapMetadata* extra = nullptr);
};

}  // namespace wheelchair_hw
