#include "wheelchair_sim/world_description.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "wheelchair_hw/atomic_file.h"
#include "wheelchair_hw/config_reader.h"
#include "wheelchair_hw/map_file.h"

namespace wheelchair_sim {

using wheelchair_hw::ConfigReader;

namespace {

// A dense build needs one byte per voxel; past this, refuse rather than thrash.
constexpr long kMaxVoxels = 400L * 1000 * 1000;
// Voxel blocks of this edge are pruned as soon as they are complete, which
// keeps the tree small while it is built.
constexpr int kPruneBlock = 32;
// OctoMap keys: voxel index i (spanning [i res, (i + 1) res)) has key i + kKeyOffset.
constexpr long kKeyOffset = 32768;

// The cells [lo, hi) of edge `res` (cell i spans [i res, (i + 1) res)) that
// the interval [a, b] overlaps by more than a hair.
struct Range {
  long lo = 0;
  long hi = 0;
  long size() const { return hi - lo; }
};

Range cellsOf(double a, double b, double res) {
  constexpr double kEps = 1e-6;  // in cells: faces on the grid touch, they do not overlap
  Range r{static_cast<long>(std::floor(a / res + kEps)), static_cast<long>(std::ceil(b / res - kEps))};
  if (r.hi <= r.lo) r.hi = r.lo + 1;
  return r;
}

struct Extent {
  Range x, y, z;
};

Extent extentOf(const WorldDescription& d) {
  if (d.boxes.empty()) throw std::runtime_error("world '" + d.name + "' has no solids");
  Extent e;
  for (std::size_t i = 0; i < d.boxes.size(); ++i) {
    const auto& b = d.boxes[i];
    const Range x = cellsOf(b.min[0], b.max[0], d.resolution);
    const Range y = cellsOf(b.min[1], b.max[1], d.resolution);
    const Range z = cellsOf(b.min[2], b.max[2], d.resolution);
    if (i == 0) {
      e = {x, y, {0, z.hi}};
      continue;
    }
    e.x = {std::min(e.x.lo, x.lo), std::max(e.x.hi, x.hi)};
    e.y = {std::min(e.y.lo, y.lo), std::max(e.y.hi, y.hi)};
    e.z.hi = std::max(e.z.hi, z.hi);
  }
  return e;
}

std::vector<double> numbers(const ConfigReader& r, const std::string& key, std::size_t count) {
  if (!r.has(key)) r.fail(key, "missing required key");
  const YAML::Node node = r.node()[key];
  if (!node.IsSequence() || node.size() != count) {
    r.fail(key, "expected a list of " + std::to_string(count) + " numbers");
  }
  std::vector<double> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::string where = key + "[" + std::to_string(i) + "]";
    if (!node[i].IsScalar()) r.fail(where, "expected a number");
    try {
      out[i] = node[i].as<double>();
    } catch (const YAML::Exception&) {
      r.fail(where, "expected a number, got '" + node[i].Scalar() + "'");
    }
    if (!std::isfinite(out[i])) r.fail(where, "must be a finite number, got '" + node[i].Scalar() + "'");
  }
  return out;
}

std::string solidName(const ConfigReader& r) {
  const std::string name = r.text("name");
  if (name.empty()) r.fail("name", "must not be empty");
  return name;
}

WorldDescription::Box parseBox(const ConfigReader& r) {
  r.allowOnly({"type", "name", "min", "max"});
  WorldDescription::Box b;
  b.name = solidName(r);
  const auto lo = numbers(r, "min", 3);
  const auto hi = numbers(r, "max", 3);
  static const char* const kAxis[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    b.min[k] = lo[k];
    b.max[k] = hi[k];
    if (!(b.max[k] > b.min[k])) {
      std::ostringstream msg;
      msg << "max " << kAxis[k] << " (" << b.max[k] << ") must be greater than min " << kAxis[k] << " ("
          << b.min[k] << ")";
      r.fail("max", msg.str());
    }
  }
  if (b.min[2] < 0.0) r.fail("min", "solids stand on the floor: min z must be >= 0");
  return b;
}

WorldDescription::Table parseTable(const ConfigReader& r) {
  r.allowOnly({"type", "name", "centre", "size", "height", "top_thickness", "leg_size"});
  WorldDescription::Table t;
  t.name = solidName(r);
  const auto centre = numbers(r, "centre", 2);
  const auto size = numbers(r, "size", 2);
  t.centre_x = centre[0];
  t.centre_y = centre[1];
  t.size_x = size[0];
  t.size_y = size[1];
  if (!(t.size_x > 0.0 && t.size_y > 0.0)) r.fail("size", "lengths must be > 0");
  t.height = r.number("height", t.height);
  if (!(t.height > 0.0)) r.fail("height", "must be > 0");
  t.top_thickness = r.number("top_thickness", t.top_thickness);
  if (!(t.top_thickness > 0.0 && t.top_thickness < t.height)) {
    r.fail("top_thickness", "must be > 0 and less than height");
  }
  t.leg_size = r.number("leg_size", t.leg_size);
  if (!(t.leg_size > 0.0 && 2.0 * t.leg_size <= std::min(t.size_x, t.size_y))) {
    r.fail("leg_size", "must be > 0 and at most half the table's shorter side");
  }
  return t;
}

}  // namespace

WorldDescription WorldDescription::load(const std::string& path) {
  return parse(ConfigReader::readText(path), path);
}

WorldDescription WorldDescription::parse(const std::string& yaml_text, const std::string& file) {
  const ConfigReader r(file, ConfigReader::parse(yaml_text, file));
  r.allowOnly({"name", "resolution", "start", "solids"});
  WorldDescription d;
  d.name = r.text("name");
  if (d.name.empty()) r.fail("name", "must not be empty");
  for (const char c : d.name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') {
      r.fail("name", "may hold only letters, digits, '_' and '-' (it names the output files)");
    }
  }
  d.resolution = r.number("resolution", d.resolution);
  if (!(d.resolution > 0.0)) r.fail("resolution", "must be > 0");
  if (r.has("start")) {
    const auto s = numbers(r, "start", 3);
    d.has_start = true;
    d.start = {s[0], s[1], s[2]};
  }

  const std::vector<ConfigReader> solids = r.list("solids");
  if (solids.empty()) r.fail("solids", "needs at least one solid");
  std::map<std::string, std::string> seen;  // solid name -> where it was defined
  for (const ConfigReader& s : solids) {
    const std::string type = s.text("type");
    std::string name;
    if (type == "box") {
      d.boxes.push_back(parseBox(s));
      name = d.boxes.back().name;
    } else if (type == "table") {
      const Table t = parseTable(s);
      d.addTable(t);
      name = t.name;
    } else {
      s.fail("type", "must be box or table, got '" + type + "'");
    }
    const auto inserted = seen.emplace(name, s.path());
    if (!inserted.second) s.fail("name", "'" + name + "' is already the name of " + inserted.first->second);
  }
  return d;
}

void WorldDescription::addTable(const Table& t) {
  const double x0 = t.centre_x - 0.5 * t.size_x, x1 = t.centre_x + 0.5 * t.size_x;
  const double y0 = t.centre_y - 0.5 * t.size_y, y1 = t.centre_y + 0.5 * t.size_y;
  const double under_top = t.height - t.top_thickness;
  boxes.push_back({t.name + ".top", {{x0, y0, under_top}}, {{x1, y1, t.height}}});
  const double leg = t.leg_size;
  const double corners[4][2] = {{x0, y0}, {x1 - leg, y0}, {x0, y1 - leg}, {x1 - leg, y1 - leg}};
  for (int i = 0; i < 4; ++i) {
    const double cx = corners[i][0], cy = corners[i][1];
    boxes.push_back({t.name + ".leg" + std::to_string(i + 1), {{cx, cy, 0.0}}, {{cx + leg, cy + leg, under_top}}});
  }
}

WorldDescription::Box WorldDescription::bounds() const {
  const Extent e = extentOf(*this);
  const double res = resolution;
  return {name, {{e.x.lo * res, e.y.lo * res, e.z.lo * res}}, {{e.x.hi * res, e.y.hi * res, e.z.hi * res}}};
}

wheelchair_hw::OccupancyGrid WorldDescription::occupancyGrid(double max_height) const {
  const Extent e = extentOf(*this);
  wheelchair_hw::OccupancyGrid grid(static_cast<int>(e.x.size()), static_cast<int>(e.y.size()), resolution, e.x.lo * resolution,
                     e.y.lo * resolution, wheelchair_hw::OccupancyGrid::kFree);
  for (const Box& b : boxes) {
    if (!(b.min[2] < max_height)) continue;  // entirely above the height that counts
    const Range x = cellsOf(b.min[0], b.max[0], resolution);
    const Range y = cellsOf(b.min[1], b.max[1], resolution);
    for (long cy = y.lo; cy < y.hi; ++cy) {
      for (long cx = x.lo; cx < x.hi; ++cx) {
        grid.set(static_cast<int>(cx - e.x.lo), static_cast<int>(cy - e.y.lo), wheelchair_hw::OccupancyGrid::kOccupied);
      }
    }
  }
  return grid;
}

std::unique_ptr<octomap::OcTree> WorldDescription::octree() const {
  const Extent e = extentOf(*this);
  const long nx = e.x.size(), ny = e.y.size(), nz = e.z.size();
  if (nx * ny * nz > kMaxVoxels) {
    throw std::runtime_error("world '" + name + "': " + std::to_string(nx * ny * nz) +
                             " voxels at this resolution is more than a dense build allows (" +
                             std::to_string(kMaxVoxels) + ")");
  }
  if (e.x.lo < -kKeyOffset || e.y.lo < -kKeyOffset || e.x.hi > kKeyOffset || e.y.hi > kKeyOffset ||
      e.z.hi > kKeyOffset) {
    throw std::runtime_error("world '" + name + "' is larger than an OctoMap can hold at this resolution");
  }

  // Which voxels of the extent some solid overlaps, x fastest.
  std::vector<uint8_t> solid(static_cast<std::size_t>(nx * ny * nz), 0);
  for (const Box& b : boxes) {
    const Range x = cellsOf(b.min[0], b.max[0], resolution);
    const Range y = cellsOf(b.min[1], b.max[1], resolution);
    const Range z = cellsOf(b.min[2], b.max[2], resolution);
    for (long iz = z.lo; iz < z.hi; ++iz) {
      for (long iy = y.lo; iy < y.hi; ++iy) {
        for (long ix = x.lo; ix < x.hi; ++ix) {
          solid[static_cast<std::size_t>(((iz - e.z.lo) * ny + (iy - e.y.lo)) * nx + (ix - e.x.lo))] = 1;
        }
      }
    }
  }

  auto tree = std::make_unique<octomap::OcTree>(resolution);
  const float occupied = tree->getClampingThresMaxLog();
  const float free = tree->getClampingThresMinLog();
  // Visits the key space depth first, so every aligned block is finished
  // before the next starts and can be pruned at once.
  auto visit = [&](auto&& self, long x0, long y0, long z0, long size) -> void {
    if (x0 >= e.x.hi || x0 + size <= e.x.lo || y0 >= e.y.hi || y0 + size <= e.y.lo || z0 >= e.z.hi ||
        z0 + size <= e.z.lo) {
      return;
    }
    if (size == 1) {
      const std::size_t i = static_cast<std::size_t>(((z0 - e.z.lo) * ny + (y0 - e.y.lo)) * nx + (x0 - e.x.lo));
      const octomap::OcTreeKey key(static_cast<octomap::key_type>(x0 + kKeyOffset),
                                   static_cast<octomap::key_type>(y0 + kKeyOffset),
                                   static_cast<octomap::key_type>(z0 + kKeyOffset));
      tree->setNodeValue(key, solid[i] ? occupied : free, true);
      return;
    }
    const long half = size / 2;
    for (int c = 0; c < 8; ++c) {
      self(self, x0 + (c & 1) * half, y0 + ((c >> 1) & 1) * half, z0 + ((c >> 2) & 1) * half, half);
    }
    if (size == kPruneBlock) tree->prune();
  };
  visit(visit, -kKeyOffset, -kKeyOffset, -kKeyOffset, 2 * kKeyOffset);
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

void WorldDescription::writeMap(const wheelchair_hw::OccupancyGrid& grid, const std::string& base_path) const {
  wheelchair_hw::MapMetadata extra;
  extra.has_start = has_start;
  extra.start = start;
  wheelchair_hw::MapFile::save(grid, base_path, &extra);
}

void WorldDescription::writeOctomap(const octomap::OcTree& tree, const std::string& path) const {
  std::ostringstream out;
  if (!tree.writeBinaryConst(out)) throw std::runtime_error(path + ": OctoMap could not encode the tree");
  std::string content = out.str();
  if (has_start) {
    // OctoMap skips '#' lines after the first; the first line must stay as it is.
    std::ostringstream line;
    line.precision(12);
    line << "# wheelchair_sim start: " << start.x << " " << start.y << " " << start.theta << "\n";
    content.insert(content.find('\n') + 1, line.str());
  }
  wheelchair_hw::AtomicFile::write(path, content);
}

}  // namespace wheelchair_sim
