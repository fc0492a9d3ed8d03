#include "wheelchair_sim/octomap_world.h"

#include <octomap/OcTree.h>
#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "wheelchair_hw/config_error.h"

namespace wheelchair_sim {

using wheelchair_hw::ConfigError;

namespace {
bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string stem(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') + 1);
  const auto dot = name.find_last_of('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

// Marks, in a grid covering the tree's extent, the cells under every occupied
// leaf whose vertical extent overlaps [z_low, z_high].
std::unique_ptr<ObstacleGrid> project(const octomap::OcTree& tree, double z_low, double z_high) {
  const double res = tree.getResolution();
  double min_x, min_y, min_z, max_x, max_y, max_z;
  tree.getMetricMin(min_x, min_y, min_z);
  tree.getMetricMax(max_x, max_y, max_z);
  if (tree.size() == 0 || !(max_x > min_x) || !(max_y > min_y)) {
    return std::make_unique<ObstacleGrid>(1, 1, res, 0.0, 0.0, std::vector<uint8_t>(1, 0));
  }
  // One free cell of margin around the extent.
  const double origin_x = std::floor(min_x / res) * res - res;
  const double origin_y = std::floor(min_y / res) * res - res;
  const int width = static_cast<int>(std::ceil((max_x - origin_x) / res)) + 1;
  const int height = static_cast<int>(std::ceil((max_y - origin_y) / res)) + 1;
  std::vector<uint8_t> cells(static_cast<std::size_t>(width) * height, 0);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double half = 0.5 * it.getSize();
    const double z = it.getZ();
    if (z + half <= z_low || z - half > z_high) continue;
    const int x0 = static_cast<int>(std::floor((it.getX() - half - origin_x) / res + 1e-6));
    const int x1 = static_cast<int>(std::floor((it.getX() + half - origin_x) / res - 1e-6));
    const int y0 = static_cast<int>(std::floor((it.getY() - half - origin_y) / res + 1e-6));
    const int y1 = static_cast<int>(std::floor((it.getY() + half - origin_y) / res - 1e-6));
    for (int cy = std::max(0, y0); cy <= std::min(height - 1, y1); ++cy) {
      for (int cx = std::max(0, x0); cx <= std::min(width - 1, x1); ++cx) {
        cells[static_cast<std::size_t>(cy) * width + cx] = 1;
      }
    }
  }
  return std::make_unique<ObstacleGrid>(width, height, res, origin_x, origin_y, std::move(cells));
}
}  // namespace

OctomapWorld::OctomapWorld(std::string name, std::shared_ptr<const octomap::OcTree> tree)
    : name_(std::move(name)), tree_(std::move(tree)) {}

OctomapWorld::~OctomapWorld() = default;

std::shared_ptr<OctomapWorld> OctomapWorld::load(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) throw ConfigError(path, "", "OctoMap file not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "cannot open OctoMap file");
  std::shared_ptr<octomap::OcTree> tree;
  if (endsWith(path, ".bt")) {
    std::string header;
    std::getline(in, header);
    if (header.rfind("# Octomap OcTree binary file", 0) != 0) {
      throw ConfigError(path, "byte 0", "not a binary OctoMap (.bt) file");
    }
    in.seekg(0);
    tree = std::make_shared<octomap::OcTree>(0.05);
    if (!tree->readBinary(in)) throw ConfigError(path, "", "corrupt binary OctoMap data");
  } else {
    std::string header;
    std::getline(in, header);
    if (header.rfind("# Octomap OcTree file", 0) != 0) throw ConfigError(path, "byte 0", "not an OctoMap (.ot) file");
    in.seekg(0);
    std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(in));
    auto* octree = dynamic_cast<octomap::OcTree*>(abstract.get());
    if (!octree) throw ConfigError(path, "", "corrupt OctoMap data or not an OcTree");
    abstract.release();
    tree.reset(octree);
  }
  if (tree->size() == 0) throw ConfigError(path, "", "the OctoMap is empty");
  return std::make_shared<OctomapWorld>(stem(path), tree);
}

const ObstacleGrid& OctomapWorld::sliceAt(double z) const {
  const double res = tree_->getResolution();
  const long key = static_cast<long>(std::floor(z / res));
  std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = slices_[key];
  if (!slot) {
    // The slice through the voxel layer containing z.
    const double centre = (key + 0.5) * res;
    slot = project(*tree_, centre - 0.25 * res, centre + 0.25 * res);
  }
  return *slot;
}

const ObstacleGrid& OctomapWorld::collisionGrid(double height) const {
  const double res = tree_->getResolution();
  const long key = static_cast<long>(std::ceil(height / res));
  std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = collision_[key];
  // Everything from the first voxel layer above the floor (z = 0) to the chair's top.
  if (!slot) slot = project(*tree_, 1e-6, key * res);
  return *slot;
}

const OccupancyGrid& OctomapWorld::referenceMap() const {
  const ObstacleGrid& obstacles = collisionGrid(2.0);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!reference_) {
    reference_ = std::make_unique<OccupancyGrid>(obstacles.width(), obstacles.height(), obstacles.resolution(),
                                                 obstacles.originX(), obstacles.originY(), OccupancyGrid::kFree);
    for (std::size_t i = 0; i < obstacles.occupiedCells().size(); ++i) {
      if (obstacles.occupiedCells()[i]) reference_->cells()[i] = OccupancyGrid::kOccupied;
    }
  }
  return *reference_;
}

bool OctomapWorld::defaultStart(wheelchair_hw::Pose2D&) const { return false; }

}  // namespace wheelchair_sim
