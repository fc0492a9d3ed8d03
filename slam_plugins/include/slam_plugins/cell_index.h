#pragma once

#include <cstdint>

namespace slam_plugins {

// Integer coordinates of a grid cell. Cell (0, 0) spans [0, r) x [0, r) in
// the map frame for resolution r, so cells exist at negative coordinates too:
// grids grow in every direction.
struct CellIndex {
  int x = 0;
  int y = 0;

  bool operator==(const CellIndex& o) const { return x == o.x && y == o.y; }
  bool operator!=(const CellIndex& o) const { return !(*this == o); }
};

}  // namespace slam_plugins
