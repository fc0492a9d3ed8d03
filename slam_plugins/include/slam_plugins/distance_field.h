#pragma once

#include <climits>
#include <cmath>
#include <cstdint>
#include <vector>

// The SSE2 code paths of the map core (distance field, scan matcher), or the
// portable ones of other CPUs (defining SLAM_PLUGINS_NO_SSE picks those here:
// a test builds them so).
#if defined(__SSE2__) && !defined(SLAM_PLUGINS_NO_SSE)
#define SLAM_PLUGINS_SSE2 1
#include <emmintrin.h>
#endif

#include "slam_plugins/cell_index.h"
#include "slam_plugins/occupancy_map.h"
#include "slam_plugins/tile_grid.h"

namespace slam_plugins {

// A bounded Euclidean distance field over a set of obstacle cells, kept up to
// date incrementally: adding or removing an obstacle only touches the cells
// whose nearest obstacle changes, with the raise / lower wavefronts of Lau,
// Sprunk and Burgard (2010, "Improved updating of Euclidean distance maps and
// Voronoi diagrams"). Every cell stores the offset to its nearest obstacle
// cell; distances are between cell centres, capped at max_distance (cells
// farther from every obstacle read max_distance).
//
// Both the per-cell state and the distances live on copy-on-write TileGrids,
// so copies are cheap and share everything not written since (a particle
// filter keeps one per particle). Tiles more than max_distance from every
// obstacle are never allocated.
//
// Use: addObstacle() / removeObstacle() (or apply() with the changes of an
// OccupancyMap insert), then update() before reading; distance() and
// interpolate() read the state of the last update().
class DistanceField {
 public:
  struct Options {
    double resolution = 0.05;  // m per cell; must match the occupancy map
    double max_distance = 1.0; // m; at most 126 cells
  };

  DistanceField() : DistanceField(Options()) {}
  explicit DistanceField(const Options& options);

  const Options& options() const { return options_; }
  double resolution() const { return options_.resolution; }
  double maxDistance() const { return max_distance_; }

  // Queue changes; both are no-ops when the cell already is in that state.
  void addObstacle(const CellIndex& c);
  void removeObstacle(const CellIndex& c);
  // Adds or removes each changed cell as its new state says.
  void apply(const std::vector<CellChange>& changes);
  // Runs the queued wavefronts. Returns the number of cells processed.
  std::size_t update();
  bool pending() const { return queued_ > 0; }

  bool isObstacle(const CellIndex& c) const { return (state_.get(c).flags & kObstacleFlag) != 0; }
  // Distance (m) from the centre of c to the centre of its nearest obstacle
  // cell, or max_distance when none is that close.
  float distance(const CellIndex& c) const { return distance_.get(c); }
  // The nearest obstacle cell; false when none is within max_distance.
  bool nearestObstacle(const CellIndex& c, CellIndex& obstacle) const;

  // The last tile corners() looked up (points of a scan mostly fall in the
  // same tile as the one before); valid until the field changes.
  struct TileCursor {
    int tx = INT_MIN, ty = INT_MIN;
    const float* cells = nullptr;
  };
  // Four floats as one vector: the distances of cells (i, j), (i + 1, j),
  // (i, j + 1) and (i + 1, j + 1), in that order.
  typedef float Corners __attribute__((vector_size(16)));
  // Those four distances; false, with nothing written, when all four lie in
  // one absent tile (they read max_distance).
  bool corners(int i, int j, Corners& d, TileCursor& cursor) const {
    constexpr int kMask = TileGrid<float>::kTileMask;
    if ((i & kMask) != kMask && (j & kMask) != kMask) {
      // All four in one tile: one lookup.
      const int tx = TileGrid<float>::tileOf(i), ty = TileGrid<float>::tileOf(j);
      if (tx != cursor.tx || ty != cursor.ty) {
        cursor.cells = distance_.tileData(tx, ty);
        cursor.tx = tx;
        cursor.ty = ty;
      }
      if (!cursor.cells) return false;
      const float* p = cursor.cells + TileGrid<float>::indexInTile(i, j);
#ifdef SLAM_PLUGINS_SSE2
      // Two 8-byte loads (GCC makes four of the generic form).
      const __m128 low = _mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(p));
      d = reinterpret_cast<Corners>(_mm_loadh_pi(low, reinterpret_cast<const __m64*>(p + TileGrid<float>::kTileSize)));
#else
      d = Corners{p[0], p[1], p[TileGrid<float>::kTileSize], p[TileGrid<float>::kTileSize + 1]};
#endif
    } else {
      d = Corners{distance_.get(i, j), distance_.get(i + 1, j), distance_.get(i, j + 1), distance_.get(i + 1, j + 1)};
    }
    return true;
  }
  bool corners(int i, int j, float& d00, float& d10, float& d01, float& d11) const {
    TileCursor cursor;
    Corners d;
    if (!corners(i, j, d, cursor)) return false;
    d00 = d[0];
    d10 = d[1];
    d01 = d[2];
    d11 = d[3];
    return true;
  }
  double inverseResolution() const { return inv_resolution_; }

  // Distance at a map point (m), bilinear between cell centres, and its
  // gradient (dimensionless) when gx, gy are given.
  double interpolate(double x, double y, double* gx = nullptr, double* gy = nullptr) const {
    const double u = x * inv_resolution_ - 0.5, v = y * inv_resolution_ - 0.5;
    // floor() without the library call (maps are far smaller than 2^31 cells).
    int i = static_cast<int>(u), j = static_cast<int>(v);
    i -= u < i ? 1 : 0;
    j -= v < j ? 1 : 0;
    const double ax = u - i, ay = v - j;
    float d00, d10, d01, d11;
    if (!corners(i, j, d00, d10, d01, d11)) {
      if (gx) *gx = 0.0;
      if (gy) *gy = 0.0;
      return max_distance_;
    }
    const double bx = 1.0 - ax, by = 1.0 - ay;
    if (gx) *gx = (by * (d10 - d00) + ay * (d11 - d01)) * inv_resolution_;
    if (gy) *gy = (bx * (d01 - d00) + ax * (d11 - d10)) * inv_resolution_;
    return by * (bx * d00 + ax * d10) + ay * (bx * d01 + ax * d11);
  }

  const TileGrid<float>& distances() const { return distance_; }
  std::size_t memoryBytes() const;

 private:
  static constexpr int8_t kNone = -128;
  static constexpr uint8_t kObstacleFlag = 1;
  static constexpr uint8_t kRaiseFlag = 2;
  static constexpr uint8_t kQueuedFlag = 4;  // queued to lower its neighbours
  struct State {
    int8_t dx = kNone, dy = kNone;  // nearest obstacle = this cell + (dx, dy); kNone: none
    uint8_t flags = 0;
    uint8_t spare = 0;
  };
  struct Entry {
    CellIndex cell;
    int priority;  // squared distance in cells when queued
  };
  // The wavefront queue; copied only while updates are pending.
  struct Queue {
    Queue() = default;
    Queue(const Queue& o) { copyPending(o); }
    Queue& operator=(const Queue& o) {
      if (this != &o) {
        buckets.clear();
        copyPending(o);
      }
      return *this;
    }
    void copyPending(const Queue& o) {
      for (const auto& b : o.buckets) {
        if (!b.empty()) {
          buckets = o.buckets;
          return;
        }
      }
    }
    std::vector<std::vector<Entry>> buckets;  // by squared distance in cells
  };

  static int squared(int dx, int dy) { return dx * dx + dy * dy; }
  void push(const CellIndex& c, int priority);
  void clearCell(const CellIndex& c, State& s);
  void raise(const CellIndex& c);
  void lower(const CellIndex& c, const State& s);
  unsigned improvable(const State* tile, int centre, const State& s) const;

  Options options_;
  double inv_resolution_;
  float max_distance_;
  int max_cells_;     // max_distance in cells (rounded down)
  int max_squared_;   // max_cells_^2
  std::vector<float> distances_;  // metres by squared distance in cells
  TileGrid<State> state_;
  TileGrid<float> distance_;
  Queue queue_;
  std::size_t queued_ = 0;
  int min_bucket_ = 0;
};

}  // namespace slam_plugins
