#include "wheelchair_sim/grid_world.h"

namespace wheelchair_sim {

GridWorld::GridWorld(std::string name, wheelchair_hw::OccupancyGrid grid, const wheelchair_hw::MapMetadata* metadata)
    : name_(std::move(name)), grid_(std::move(grid)), obstacles_(grid_) {
  if (metadata && metadata->has_start) {
    has_start_ = true;
    start_ = metadata->start;
  }
}

GridWorld GridWorld::load(const std::string& yaml_path) {
  wheelchair_hw::MapMetadata meta;
  wheelchair_hw::OccupancyGrid grid = wheelchair_hw::MapFile::load(yaml_path, &meta);
  std::string name = yaml_path.substr(yaml_path.find_last_of('/') + 1);
  if (name.size() > 5 && name.compare(name.size() - 5, 5, ".yaml") == 0) name.resize(name.size() - 5);
  return GridWorld(name, std::move(grid), &meta);
}

bool GridWorld::defaultStart(wheelchair_hw::Pose2D& start) const {
  if (has_start_) start = start_;
  return has_start_;
}

}  // namespace wheelchair_sim
