#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "wheelchair_sim/world.h"

namespace octomap {
class OcTree;
}

namespace wheelchair_sim {

// A 3D world from an OctoMap (.bt or .ot). A LiDAR at height z sees the
// occupied voxels of the horizontal slice through z; the chair collides with
// any occupied voxel between the floor and its height. Slices are built on
// first use and cached (thread-safe). A header comment line
// "# wheelchair_sim start: x y yaw" in a .bt file gives the default start.
class OctomapWorld : public World {
 public:
  OctomapWorld(std::string name, std::shared_ptr<const octomap::OcTree> tree, bool has_start = false,
               const wheelchair_hw::Pose2D& start = {});
  ~OctomapWorld() override;
  // Throws wheelchair_hw::ConfigError naming the file on bad input.
  static std::shared_ptr<OctomapWorld> load(const std::string& path);

  std::string name() const override { return name_; }
  const ObstacleGrid& sliceAt(double z) const override;
  const ObstacleGrid& collisionGrid(double height) const override;
  const wheelchair_hw::OccupancyGrid& referenceMap() const override;
  bool defaultStart(wheelchair_hw::Pose2D& start) const override;

 private:
  std::string name_;
  std::shared_ptr<const octomap::OcTree> tree_;
  bool has_start_ = false;
  wheelchair_hw::Pose2D start_;
  mutable std::mutex mutex_;
  mutable std::map<long, std::unique_ptr<ObstacleGrid>> slices_;
  mutable std::map<long, std::unique_ptr<ObstacleGrid>> collision_;
  mutable std::unique_ptr<wheelchair_hw::OccupancyGrid> reference_;
};

}  // namespace wheelchair_sim
