#pragma once

#include <cstdint>
#include <vector>

#include "wheelchair_hw/occupancy_grid.h"

namespace wheelchair_sim {

// A binary obstacle grid with its Euclidean distance field, what the ray
// caster and the collision checker read.
class ObstacleGrid {
 public:
  ObstacleGrid() = default;
  enum class Unknown { kObstacle, kFree };
  // Cells with value >= threshold are obstacles; unknown cells (< 0) are obstacles unless told
  // otherwise, so that a chair cannot drive, nor a ray pass, where the map never looked.
  explicit ObstacleGrid(const wheelchair_hw::OccupancyGrid& grid, Unknown unknown = Unknown::kObstacle,
                        int8_t threshold = 50);
  ObstacleGrid(int width, int height, double resolution, double origin_x, double origin_y,
               std::vector<uint8_t> occupied);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  double originX() const { return origin_x_; }
  double originY() const { return origin_y_; }
  bool inside(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width_ && cy < height_; }
  std::size_t index(int cx, int cy) const {
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(cx);
  }
  bool occupied(int cx, int cy) const { return occupied_[index(cx, cy)] != 0; }
  // Distance (in cells) from this cell's centre to the nearest obstacle cell's centre.
  float distance(int cx, int cy) const { return distance_[index(cx, cy)]; }
  // Distance in metres from a world point's cell to the nearest obstacle; +inf if none.
  double clearance(double x, double y) const;
  bool occupiedAt(double x, double y) const;

  const std::vector<uint8_t>& occupiedCells() const { return occupied_; }
  const std::vector<float>& distances() const { return distance_; }

 private:
  void computeDistanceField();
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.05;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  std::vector<uint8_t> occupied_;
  std::vector<float> distance_;
};

}  // namespace wheelchair_sim
