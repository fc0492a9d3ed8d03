#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace wheelchair_hw {

// A 2D occupancy grid with nav_msgs/OccupancyGrid conventions: row-major,
// row 0 at the lowest y, cell (0, 0) has its lower-left corner at the origin;
// values -1 unknown, 0 free .. 100 occupied.
class OccupancyGrid {
 public:
  static constexpr int8_t kUnknown = -1;
  static constexpr int8_t kFree = 0;
  static constexpr int8_t kOccupied = 100;

  OccupancyGrid() = default;
  OccupancyGrid(int width, int height, double resolution, double origin_x, double origin_y,
                int8_t fill = kUnknown);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  double originX() const { return origin_x_; }
  double originY() const { return origin_y_; }

  bool inside(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width_ && cy < height_; }
  int8_t at(int cx, int cy) const { return cells_[index(cx, cy)]; }
  void set(int cx, int cy, int8_t value) { cells_[index(cx, cy)] = value; }
  std::size_t index(int cx, int cy) const {
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(cx);
  }

  // Cell containing a world point; false when the point lies outside the grid.
  bool cellOf(double x, double y, int& cx, int& cy) const {
    cx = static_cast<int>(std::floor((x - origin_x_) / resolution_));
    cy = static_cast<int>(std::floor((y - origin_y_) / resolution_));
    return inside(cx, cy);
  }
  double centreX(int cx) const { return origin_x_ + (cx + 0.5) * resolution_; }
  double centreY(int cy) const { return origin_y_ + (cy + 0.5) * resolution_; }

  const std::vector<int8_t>& cells() const { return cells_; }
  std::vector<int8_t>& cells() { return cells_; }

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.05;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  std::vector<int8_t> cells_;
};

}  // namespace wheelchair_hw
