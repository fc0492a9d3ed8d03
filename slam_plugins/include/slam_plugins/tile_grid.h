#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include "slam_plugins/cell_index.h"

namespace slam_plugins {

// A sparse-dense 2D grid of T (Pedrosa et al. 2018, "A sparse-dense approach
// for efficient grid mapping"): square tiles of 2^TileBits x 2^TileBits cells
// (32 x 32 by default), each held by a shared_ptr and allocated on first
// write; cells of absent tiles read as the background value. The grid grows
// in any direction (cell coordinates may be negative).
//
// Copy-on-write: copying a TileGrid copies only the tile index (one
// shared_ptr per tile); the copy and the original share every tile until one
// of them writes to it, which clones that tile first. A particle filter can
// therefore copy a whole map per particle and pay only for the tiles each
// particle changes.
//
// Thread safety: as std containers. Distinct TileGrid objects may be used from
// different threads even when they share tiles (a tile is never written while
// shared); one object must not be written and read (or copied) concurrently.
//
// Reads cost one bounds check and two loads: get() is meant for hot loops.
template <typename T, int TileBits = 5>
class TileGrid {
 public:
  static constexpr int kTileBits = TileBits;
  static constexpr int kTileSize = 1 << TileBits;
  static constexpr int kTileMask = kTileSize - 1;
  static constexpr int kTileCells = kTileSize * kTileSize;
  // Cells of one tile, row-major: cell (x, y) of the tile at [y * kTileSize + x].
  using Tile = std::array<T, kTileCells>;

  explicit TileGrid(const T& background = T()) : background_(background) {}

  const T& background() const { return background_; }

  // Tile coordinate of a cell coordinate (floor division) and the cell's
  // place inside its tile.
  static int tileOf(int c) { return c >> kTileBits; }  // arithmetic shift: floor for negatives too
  static int indexInTile(int x, int y) { return ((y & kTileMask) << kTileBits) | (x & kTileMask); }

  // The cell's value; the background when its tile is absent.
  const T& get(int x, int y) const {
    const T* t = tileData(tileOf(x), tileOf(y));
    return t ? t[indexInTile(x, y)] : background_;
  }
  const T& get(const CellIndex& c) const { return get(c.x, c.y); }

  // The cells of tile (tx, ty), or nullptr when it is absent.
  const T* tileData(int tx, int ty) const {
    const unsigned ix = static_cast<unsigned>(tx - tx0_), iy = static_cast<unsigned>(ty - ty0_);
    if (ix >= static_cast<unsigned>(tw_) || iy >= static_cast<unsigned>(th_)) return nullptr;
    const Tile* t = index_[iy * static_cast<unsigned>(tw_) + ix].get();
    return t ? t->data() : nullptr;
  }

  // Writable cell: allocates its tile (filled with the background) or clones
  // it when it is shared with a copy.
  T& at(int x, int y) { return mutableTileData(tileOf(x), tileOf(y))[indexInTile(x, y)]; }
  T& at(const CellIndex& c) { return at(c.x, c.y); }
  void set(int x, int y, const T& value) { at(x, y) = value; }

  // Writable cells of tile (tx, ty), allocated or un-shared as at() does.
  T* mutableTileData(int tx, int ty) {
    std::shared_ptr<Tile>& p = slot(tx, ty);
    if (!p) {
      p = std::make_shared<Tile>();
      p->fill(background_);
    } else if (p.use_count() > 1) {
      // Only this grid can hand out new references to a tile it holds alone,
      // so use_count() == 1 is a safe test for "not shared".
      p = std::make_shared<Tile>(*p);
    }
    return p->data();
  }

  bool hasTile(int tx, int ty) const { return tileData(tx, ty) != nullptr; }
  // True when this grid and `other` hold the very same tile object.
  bool sharesTileWith(const TileGrid& other, int tx, int ty) const {
    const T* a = tileData(tx, ty);
    return a != nullptr && a == other.tileData(tx, ty);
  }

  // Allocated tiles, and how many of them are shared with another grid.
  std::size_t tileCount() const {
    std::size_t n = 0;
    for (const auto& p : index_) n += p ? 1 : 0;
    return n;
  }
  std::size_t sharedTileCount() const {
    std::size_t n = 0;
    for (const auto& p : index_) n += (p && p.use_count() > 1) ? 1 : 0;
    return n;
  }
  bool empty() const { return tileCount() == 0; }

  // Inclusive cell bounds of the allocated tiles; false when there are none.
  bool cellBounds(CellIndex& min, CellIndex& max) const {
    bool any = false;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    for (int iy = 0; iy < th_; ++iy) {
      for (int ix = 0; ix < tw_; ++ix) {
        if (!index_[static_cast<std::size_t>(iy) * tw_ + ix]) continue;
        const int tx = tx0_ + ix, ty = ty0_ + iy;
        if (!any) {
          x0 = x1 = tx;
          y0 = y1 = ty;
          any = true;
        }
        x0 = std::min(x0, tx);
        x1 = std::max(x1, tx);
        y0 = std::min(y0, ty);
        y1 = std::max(y1, ty);
      }
    }
    if (!any) return false;
    min = {x0 * kTileSize, y0 * kTileSize};
    max = {(x1 + 1) * kTileSize - 1, (y1 + 1) * kTileSize - 1};
    return true;
  }

  // Calls f(tx, ty, const T* cells) for every allocated tile, row by row.
  template <typename F>
  void forEachTile(F&& f) const {
    for (int iy = 0; iy < th_; ++iy) {
      for (int ix = 0; ix < tw_; ++ix) {
        const auto& p = index_[static_cast<std::size_t>(iy) * tw_ + ix];
        if (p) f(tx0_ + ix, ty0_ + iy, static_cast<const T*>(p->data()));
      }
    }
  }

  // Bytes held: the index plus each tile divided among the grids sharing it
  // (so that the sum over copies counts every tile once).
  std::size_t memoryBytes() const {
    std::size_t bytes = sizeof(*this) + index_.capacity() * sizeof(std::shared_ptr<Tile>);
    for (const auto& p : index_) {
      if (p) bytes += (sizeof(Tile) + 16) / static_cast<std::size_t>(std::max<long>(1, p.use_count()));
    }
    return bytes;
  }

  void clear() {
    index_.clear();
    tx0_ = ty0_ = tw_ = th_ = 0;
  }

 private:
  std::shared_ptr<Tile>& slot(int tx, int ty) {
    if (tx < tx0_ || ty < ty0_ || tx >= tx0_ + tw_ || ty >= ty0_ + th_) grow(tx, ty);
    return index_[static_cast<std::size_t>(ty - ty0_) * tw_ + (tx - tx0_)];
  }

  // Re-lays the index so that it covers tile (tx, ty), with slack on the
  // side that grew so that a map growing steadily re-lays it rarely.
  void grow(int tx, int ty) {
    if (tw_ == 0) {
      tx0_ = tx - 2;
      ty0_ = ty - 2;
      tw_ = th_ = 5;
      index_.assign(25, nullptr);
      return;
    }
    const int slack_x = std::max(4, tw_ / 2), slack_y = std::max(4, th_ / 2);
    int x0 = tx0_, y0 = ty0_, x1 = tx0_ + tw_, y1 = ty0_ + th_;  // [x0, x1)
    if (tx < x0) x0 = tx - slack_x;
    if (tx >= x1) x1 = tx + 1 + slack_x;
    if (ty < y0) y0 = ty - slack_y;
    if (ty >= y1) y1 = ty + 1 + slack_y;
    const int w = x1 - x0, h = y1 - y0;
    std::vector<std::shared_ptr<Tile>> index(static_cast<std::size_t>(w) * h);
    for (int iy = 0; iy < th_; ++iy) {
      for (int ix = 0; ix < tw_; ++ix) {
        index[static_cast<std::size_t>(iy + ty0_ - y0) * w + (ix + tx0_ - x0)] =
            std::move(index_[static_cast<std::size_t>(iy) * tw_ + ix]);
      }
    }
    index_.swap(index);
    tx0_ = x0;
    ty0_ = y0;
    tw_ = w;
    th_ = h;
  }

  std::vector<std::shared_ptr<Tile>> index_;  // tw_ x th_ tiles from (tx0_, ty0_), row-major
  int tx0_ = 0, ty0_ = 0, tw_ = 0, th_ = 0;
  T background_;
};

}  // namespace slam_plugins
