#include "wheelchair_sim/octomap_world.h"

#include <octomap/OcTree.h>
#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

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

// OctoMap's binary reader trusts its input: past the end of a truncated file
// it decodes uninitialised bytes, and it recurses once per level without a
// depth limit, so corrupt data can overflow the stack. This walks the node
// stream of a .bt file without building anything and throws a ConfigError on
// a bad header, data that ends early, a tree deeper than 16 levels or a node
// count that does not match the header.
void checkBinaryOctomap(const std::string& path, const std::string& content) {
  std::size_t pos = 0;
  unsigned long expected = 0;
  bool have_size = false, have_res = false, have_data = false;
  while (!have_data) {
    const std::size_t eol = content.find('\n', pos);
    if (eol == std::string::npos) throw ConfigError(path, "byte " + std::to_string(pos), "truncated OctoMap header");
    std::istringstream line(content.substr(pos, eol - pos));
    const std::string where = "byte " + std::to_string(pos);
    pos = eol + 1;
    std::string token;
    if (!(line >> token) || token[0] == '#') continue;
    if (token == "data") {
      have_data = true;
    } else if (token == "size") {
      long value = -1;
      if (!(line >> value) || value < 0) throw ConfigError(path, where, "bad 'size' in the OctoMap header");
      expected = static_cast<unsigned long>(value);
      have_size = true;
    } else if (token == "res") {
      double res = 0.0;
      if (!(line >> res) || !(res > 0.0) || !std::isfinite(res)) {
        throw ConfigError(path, where, "bad 'res' in the OctoMap header");
      }
      have_res = true;
    }
  }
  if (!have_size || !have_res) throw ConfigError(path, "", "the OctoMap header lacks 'size' or 'res'");
  if (expected == 0) return;

  // Each node is 2 bytes holding a 2-bit code per child (00 none, 01 free
  // leaf, 10 occupied leaf, 11 inner); inner children follow depth first.
  constexpr std::size_t kMaxDepth = 16;
  std::vector<int> inner_left{1};  // per open level: inner nodes still to read (the root first)
  unsigned long nodes = 1;
  while (!inner_left.empty()) {
    if (inner_left.back() == 0) {
      inner_left.pop_back();
      continue;
    }
    --inner_left.back();
    const std::size_t depth = inner_left.size() - 1;  // of the node read now
    if (pos + 2 > content.size()) {
      throw ConfigError(path, "byte " + std::to_string(pos), "OctoMap data ends early (truncated file?)");
    }
    int inner = 0;
    for (int b = 0; b < 2; ++b) {
      const unsigned char bits = static_cast<unsigned char>(content[pos + b]);
      for (int child = 0; child < 4; ++child) {
        const int code = (bits >> (2 * child)) & 3;
        nodes += code != 0;
        inner += code == 3;
      }
    }
    if (inner > 0 && depth + 1 >= kMaxDepth) {
      throw ConfigError(path, "byte " + std::to_string(pos), "OctoMap data is deeper than 16 levels");
    }
    pos += 2;
    inner_left.push_back(inner);
  }
  if (nodes != expected) {
    throw ConfigError(path, "size",
                      "the OctoMap data holds " + std::to_string(nodes) + " nodes, the header says " +
                          std::to_string(expected));
  }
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

OctomapWorld::OctomapWorld(std::string name, std::shared_ptr<const octomap::OcTree> tree, bool has_start,
                           const wheelchair_hw::Pose2D& start)
    : name_(std::move(name)), tree_(std::move(tree)), has_start_(has_start), start_(start) {}

OctomapWorld::~OctomapWorld() = default;

std::shared_ptr<OctomapWorld> OctomapWorld::load(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) throw ConfigError(path, "", "OctoMap file not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "cannot open OctoMap file");
  std::shared_ptr<octomap::OcTree> tree;
  bool has_start = false;
  wheelchair_hw::Pose2D start;
  if (endsWith(path, ".bt")) {
    std::string header;
    std::getline(in, header);
    if (header.rfind("# Octomap OcTree binary file", 0) != 0) {
      throw ConfigError(path, "byte 0", "not a binary OctoMap (.bt) file");
    }
    in.seekg(0);
    std::ostringstream content;
    content << in.rdbuf();
    if (in.bad()) throw ConfigError(path, "", "read error");
    checkBinaryOctomap(path, content.str());
    // The project's start pose, if the header carries one.
    const std::string tag = "\n# wheelchair_sim start:";
    const std::size_t at = content.str().find(tag);
    const std::size_t data_at = content.str().find("\ndata\n");
    if (at != std::string::npos && at < data_at) {
      std::istringstream fields(content.str().substr(at + tag.size(), 200));
      if (!(fields >> start.x >> start.y >> start.theta) || !std::isfinite(start.x + start.y + start.theta)) {
        throw ConfigError(path, "byte " + std::to_string(at + 1), "bad 'wheelchair_sim start' header line");
      }
      has_start = true;
    }
    std::istringstream data(content.str());
    tree = std::make_shared<octomap::OcTree>(0.05);
    if (!tree->readBinary(data)) throw ConfigError(path, "", "corrupt binary OctoMap data");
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
  return std::make_shared<OctomapWorld>(stem(path), tree, has_start, start);
}

const ObstacleGrid& OctomapWorld::sliceAt(double z) const {
  const double res = tree_->getResolution();
  // The small epsilon keeps z = 0.30 in the layer [0.30, 0.35) despite 0.3 / 0.05 = 5.999...
  const long key = static_cast<long>(std::floor(z / res + 1e-9));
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

const wheelchair_hw::OccupancyGrid& OctomapWorld::referenceMap() const {
  const ObstacleGrid& obstacles = collisionGrid(2.0);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!reference_) {
    reference_ = std::make_unique<wheelchair_hw::OccupancyGrid>(obstacles.width(), obstacles.height(), obstacles.resolution(),
                                                 obstacles.originX(), obstacles.originY(), wheelchair_hw::OccupancyGrid::kFree);
    for (std::size_t i = 0; i < obstacles.occupiedCells().size(); ++i) {
      if (obstacles.occupiedCells()[i]) reference_->cells()[i] = wheelchair_hw::OccupancyGrid::kOccupied;
    }
  }
  return *reference_;
}

bool OctomapWorld::defaultStart(wheelchair_hw::Pose2D& start) const {
  if (has_start_) start = start_;
  return has_start_;
}

}  // namespace wheelchair_sim
