#include "slam_plugins/occupancy_map.h"

#include <algorithm>
#include <stdexcept>

#include "slam_plugins/grid_ray.h"

namespace slam_plugins {

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;

namespace {
constexpr uint8_t kUntouched = 0;
constexpr uint8_t kTouched = 1;
}  // namespace

OccupancyMap::OccupancyMap(const Options& options)
    : options_(options),
      inv_resolution_(1.0 / options.resolution),
      occupied_threshold_(static_cast<float>(options.occupied_threshold)),
      free_threshold_(static_cast<float>(options.free_threshold)),
      grid_(0.0f) {
  if (!(options.resolution > 0.0)) throw std::invalid_argument("OccupancyMap: resolution must be > 0");
  if (!(options.hit > 0.0)) throw std::invalid_argument("OccupancyMap: hit must be > 0");
  if (!(options.miss < 0.0)) throw std::invalid_argument("OccupancyMap: miss must be < 0");
  if (!(options.min_log_odds < 0.0 && options.max_log_odds > 0.0))
    throw std::invalid_argument("OccupancyMap: need min_log_odds < 0 < max_log_odds");
  if (!(options.occupied_threshold >= 0.0 && options.occupied_threshold < options.max_log_odds))
    throw std::invalid_argument("OccupancyMap: occupied_threshold must be in [0, max_log_odds)");
  if (!(options.free_threshold <= options.occupied_threshold && options.free_threshold > options.min_log_odds))
    throw std::invalid_argument("OccupancyMap: free_threshold must be in (min_log_odds, occupied_threshold]");
  if (!(options.max_free_range >= 0.0)) throw std::invalid_argument("OccupancyMap: max_free_range must be >= 0");
}

bool OccupancyMap::update(const CellIndex& c, double delta) {
  const float old = grid_.get(c);
  const float now = stepped(old, delta);
  if (now == old) return false;  // saturated: no write, so a shared tile stays shared
  grid_.at(c) = now;
  return flips(old, now);
}

void OccupancyMap::insert(const PointCloud& cloud, const Pose2D& pose, std::vector<CellChange>* changes) {
  Scratch& s = scratch_;
  s.ox.clear();
  s.oy.clear();
  s.ex.clear();
  s.ey.clear();
  s.is_hit.clear();
  s.group_of.clear();
  const double inv = inv_resolution_;
  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
  auto extend = [&](double x, double y) {
    min_x = std::min(min_x, x);
    max_x = std::max(max_x, x);
    min_y = std::min(min_y, y);
    max_y = std::max(max_y, y);
  };
  for (std::size_t gi = 0; gi < cloud.groups.size(); ++gi) {
    const PointCloud::Group& g = cloud.groups[gi];
    const Pose2D origin = pose * g.origin;
    const double ox = origin.x * inv, oy = origin.y * inv;
    s.ox.push_back(ox);
    s.oy.push_back(oy);
    extend(ox, oy);
    for (int pass = 0; pass < 2; ++pass) {
      const auto& points = pass == 0 ? g.hits : g.misses;
      for (const auto& p : points) {
        double wx, wy;
        pose.transformPoint(p.x, p.y, wx, wy);
        double ex = wx * inv, ey = wy * inv;
        if (pass == 1 && options_.max_free_range > 0.0) {
          const double len = std::hypot(ex - ox, ey - oy), max_len = options_.max_free_range * inv;
          if (len > max_len) {
            ex = ox + (ex - ox) * (max_len / len);
            ey = oy + (ey - oy) * (max_len / len);
          }
        }
        s.ex.push_back(ex);
        s.ey.push_back(ey);
        s.is_hit.push_back(pass == 0 ? 1 : 0);
        s.group_of.push_back(static_cast<uint32_t>(gi));
        extend(ex, ey);
      }
    }
  }
  if (s.ex.empty()) return;

  // One mark per cell of the bounding box: each cell is updated once per insert.
  const int x0 = static_cast<int>(std::floor(min_x)), y0 = static_cast<int>(std::floor(min_y));
  const int w = static_cast<int>(std::floor(max_x)) - x0 + 1, h = static_cast<int>(std::floor(max_y)) - y0 + 1;
  s.marks.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), kUntouched);
  auto mark = [&](int cx, int cy) -> uint8_t& {
    return s.marks[static_cast<std::size_t>(cy - y0) * static_cast<std::size_t>(w) + static_cast<std::size_t>(cx - x0)];
  };
  const double hit = options_.hit, miss = options_.miss;
  // update() with the last tile's cells at hand (rays stay in one tile for a while).
  // (writable: the same tile once written to, then allocated and not shared.)
  int cursor_tx = 0, cursor_ty = 0;
  const float* cursor = nullptr;
  float* writable = nullptr;
  bool cursor_valid = false;
  auto apply = [&](int cx, int cy, double delta) {
    const int tx = TileGrid<float>::tileOf(cx), ty = TileGrid<float>::tileOf(cy);
    if (!cursor_valid || tx != cursor_tx || ty != cursor_ty) {
      cursor = grid_.tileData(tx, ty);
      writable = nullptr;
      cursor_tx = tx;
      cursor_ty = ty;
      cursor_valid = true;
    }
    const int k = TileGrid<float>::indexInTile(cx, cy);
    const float old = cursor ? cursor[k] : grid_.background();
    const float now = stepped(old, delta);
    if (now == old) return;  // saturated: no write, so a shared tile stays shared
    if (!writable) cursor = writable = grid_.mutableTileData(tx, ty);
    writable[k] = now;
    if (flips(old, now) && changes) changes->push_back({CellIndex{cx, cy}, now > occupied_threshold_, now});
  };

  // Hits first, so that the misses of other beams skip those cells.
  for (std::size_t i = 0; i < s.ex.size(); ++i) {
    if (!s.is_hit[i]) continue;
    const int cx = static_cast<int>(std::floor(s.ex[i])), cy = static_cast<int>(std::floor(s.ey[i]));
    uint8_t& m = mark(cx, cy);
    if (m != kUntouched) continue;
    m = kTouched;
    apply(cx, cy, hit);
  }
  for (std::size_t i = 0; i < s.ex.size(); ++i) {
    const uint32_t gi = s.group_of[i];
    // A return's own cell is a hit; the end of a beam without return is free.
    traceGridRay(s.ox[gi], s.oy[gi], s.ex[i], s.ey[i], !s.is_hit[i], [&](int cx, int cy) {
      uint8_t& m = mark(cx, cy);
      if (m != kUntouched) return;
      m = kTouched;
      apply(cx, cy, miss);
    });
  }
}

std::vector<CellIndex> OccupancyMap::occupiedCells() const {
  std::vector<CellIndex> out;
  const int n = TileGrid<float>::kTileSize;
  grid_.forEachTile([&](int tx, int ty, const float* cells) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        if (cells[j * n + i] > occupied_threshold_) out.push_back({tx * n + i, ty * n + j});
      }
    }
  });
  return out;
}

OccupancyGrid OccupancyMap::toOccupancyGrid(Export mode, int margin) const {
  const int n = TileGrid<float>::kTileSize;
  bool any = false;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  grid_.forEachTile([&](int tx, int ty, const float* cells) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        if (cells[j * n + i] == 0.0f) continue;
        const int cx = tx * n + i, cy = ty * n + j;
        if (!any) {
          x0 = x1 = cx;
          y0 = y1 = cy;
          any = true;
        }
        x0 = std::min(x0, cx);
        x1 = std::max(x1, cx);
        y0 = std::min(y0, cy);
        y1 = std::max(y1, cy);
      }
    }
  });
  const double r = options_.resolution;
  if (!any) return OccupancyGrid(0, 0, r, 0.0, 0.0);
  margin = std::max(0, margin);
  x0 -= margin;
  y0 -= margin;
  x1 += margin;
  y1 += margin;
  OccupancyGrid out(x1 - x0 + 1, y1 - y0 + 1, r, x0 * r, y0 * r, OccupancyGrid::kUnknown);
  grid_.forEachTile([&](int tx, int ty, const float* cells) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const float l = cells[j * n + i];
        if (l == 0.0f) continue;
        const int cx = tx * n + i - x0, cy = ty * n + j - y0;
        int8_t v;
        if (mode == Export::kTrinary) {
          v = l > occupied_threshold_ ? OccupancyGrid::kOccupied : (l < 0.0f ? OccupancyGrid::kFree : OccupancyGrid::kUnknown);
        } else {
          v = static_cast<int8_t>(std::lround(100.0 / (1.0 + std::exp(-static_cast<double>(l)))));
        }
        out.set(cx, cy, v);
      }
    }
  });
  return out;
}

}  // namespace slam_plugins
