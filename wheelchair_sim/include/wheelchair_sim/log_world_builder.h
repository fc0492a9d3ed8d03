#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_sim/carmen_log.h"
#include "wheelchair_hw/occupancy_grid.h"

namespace wheelchair_sim {

// Builds a simulation world (a trinary occupancy grid) from laser scans with
// known poses, e.g. the SLAM-corrected scans of a CARMEN log.
//
// Every beam is traced with an exact grid traversal from the laser to its
// endpoint: each cell it crosses gets a miss, the endpoint cell a hit. A
// cell is occupied when hits / (hits + misses) >= occupied_ratio and it has
// at least min_hits hits; free when it has misses and its hit ratio is below
// free_ratio; otherwise unknown. Finally the occupied cells are closed
// morphologically so that walls have no gaps a simulated ray can slip
// through (see closing_radius).
//
// The defaults were chosen on the four radish logs with two measures: how
// many logged beams a RayCaster in the built map reproduces within 15 cm,
// and how many rays cast in all directions from the logged poses leave the
// map without hitting anything ("escape"). Numbers in log_world_builder.cpp.
class LogWorldBuilder {
 public:
  struct Options {
    // Cell size (m).
    double resolution = 0.05;
    // Readings at or below this (m) are invalid (a SICK reports 0 when
    // dazzled) and are skipped.
    double min_range = 0.02;
    // Readings at or above this (m) are "no return": the laser's maximum
    // value (50 m in aces, 81.83 m in intel, 81.91 m in csail and fr079) or
    // a reading too long to trust (the pose's angular error moves a 40 m
    // endpoint by several cells).
    double max_range = 40.0;
    // A no-return beam marks no endpoint; with this > 0 the cells up to this
    // range (m) along it get a miss. Default 0: no-return beams are skipped.
    // They mostly leave through windows and open doors, so tracing them
    // floods the outside with free cells and, with the poses' angular error,
    // erodes window frames and the walls they graze: tracing 8 m raised the
    // escape rate of fr079 from 0.04 % to 1 % and of csail from 0.4 % to 1.2 %.
    double no_return_free_range = 0.0;
    // Unknown border around everything the scans touched (m).
    double margin = 1.0;
    // Occupied: hit ratio >= occupied_ratio and hits >= min_hits.
    double occupied_ratio = 0.25;
    int min_hits = 1;
    // Free: at least one miss and hit ratio < free_ratio (<= occupied_ratio).
    double free_ratio = 0.25;
    // Morphological closing (dilation then erosion with a square of side
    // 2 r + 1 cells) of the occupied cells: fills gaps of up to 2 r cells in
    // a wall, where beams 1 degree apart left cells unhit, without thickening
    // the wall the way a dilation would (a one-cell dilation narrows every
    // doorway by 10 cm, which a 0.65 m wide wheelchair notices). The simulated
    // LiDAR treats unknown as free, so an unclosed gap lets rays out of the
    // building. Walls stay 8-connected at least, which the RayCaster's exact
    // traversal cannot slip through diagonally. 0 disables it.
    int closing_radius = 1;
    // The start pose needs this much clearance (m) to the nearest occupied
    // cell; 0.5 m leaves a 1.2 m x 0.65 m wheelchair rotating about its
    // axle room to move.
    double start_clearance = 0.5;
    // Refuse to build a grid with more cells than this (bad poses).
    std::size_t max_cells = 200u * 1000u * 1000u;
  };

  struct Result {
    wheelchair_hw::OccupancyGrid grid;
    // Start pose: the first scan pose with start_clearance in the finished
    // grid, else the free one with the most clearance (has_start is false
    // when no scan pose lies in a free cell).
    bool has_start = false;
    wheelchair_hw::Pose2D start;
    std::size_t start_scan = 0;
    double start_clearance = 0.0;  // m
    // What the scans contributed.
    std::size_t scans_used = 0;
    std::size_t beams_hit = 0;        // beams with an endpoint
    std::size_t beams_no_return = 0;  // at or above max_range
    std::size_t beams_invalid = 0;    // at or below min_range
    // Cell counts of the result, and cells the closing made occupied.
    std::size_t occupied_cells = 0;
    std::size_t free_cells = 0;
    std::size_t closed_cells = 0;
    // Bounding box of the laser poses and traced beams (m).
    double min_x = 0.0, min_y = 0.0, max_x = 0.0, max_y = 0.0;
  };

  LogWorldBuilder() : LogWorldBuilder(Options()) {}
  // Throws std::invalid_argument on options out of range.
  explicit LogWorldBuilder(const Options& options);

  // Throws std::invalid_argument when no scan has a usable beam and
  // std::runtime_error when the grid would exceed max_cells.
  Result build(const std::vector<CarmenLog::Scan>& scans) const;

  // Morphological closing of a w x h binary image (row-major, non-zero =
  // set) with a (2 radius + 1)^2 square; cells outside the image count as
  // set for the erosion so that the result contains the input.
  static std::vector<uint8_t> close(const std::vector<uint8_t>& cells, int width, int height, int radius);

  const Options& options() const { return options_; }

 private:
  Options options_;
};

}  // namespace wheelchair_sim
