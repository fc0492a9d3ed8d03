#include "wheelchair_hw/occupancy_grid.h"

#include <stdexcept>

namespace wheelchair_hw {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution, double origin_x,
                             double origin_y, int8_t fill)
    : width_(width), height_(height), resolution_(resolution), origin_x_(origin_x), origin_y_(origin_y) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("grid size must be positive");
  if (!(resolution > 0.0)) throw std::invalid_argument("grid resolution must be positive");
  cells_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
}

}  // namespace wheelchair_hw
