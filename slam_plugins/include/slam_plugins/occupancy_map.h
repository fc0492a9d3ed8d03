#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "slam_plugins/cell_index.h"
#include "slam_plugins/point_cloud.h"
#include "slam_plugins/tile_grid.h"
#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_hw/pose2d.h"

namespace slam_plugins {

// A cell whose occupied state flipped during an insert.
struct CellChange {
  CellIndex cell;
  bool occupied = false;  // its new state
  float log_odds = 0.0f;  // its new log-odds
};

// A log-odds occupancy grid on a copy-on-write TileGrid: cheap to copy, grows
// in every direction. Cell (i, j) spans [i r, (i+1) r) x [j r, (j+1) r) in
// the map frame for resolution r.
//
// insert() traces every beam of a PointCloud from its sensor origin with an
// exact grid traversal: the cells a beam crosses get a miss, its endpoint
// cell a hit. Within one insert each cell is updated once, and a hit wins
// over a miss (a wall seen at a grazing angle is not erased by the beams
// that brush past it). Values are clamped to [min_log_odds, max_log_odds];
// a cell never updated has log-odds 0 and counts as unknown.
class OccupancyMap {
 public:
  struct Options {
    double resolution = 0.05;    // m per cell
    double hit = 0.85;           // log-odds added at an endpoint (p = 0.70)
    double miss = -0.4;          // log-odds added to a crossed cell (p = 0.40)
    double min_log_odds = -2.0;  // clamp (p = 0.12): a wall that appears is mapped after 3 hits
    double max_log_odds = 3.5;   // clamp (p = 0.97): a wall that goes takes 10 misses to clear
    // A cell is occupied when its log-odds exceed this (0: p > 0.5, i.e. one hit suffices).
    double occupied_threshold = 0.0;
    // When below occupied_threshold, insert() also reports cells whose
    // log-odds crossed this one, so that a user can keep a cell an obstacle
    // until it falls below it (hysteresis, see LikelihoodFieldMap).
    double free_threshold = 0.0;
    // Beams without a return clear free space up to this range (m); 0: their full length.
    double max_free_range = 0.0;
  };

  enum class Export {
    kTrinary,      // 0 free, 100 occupied, -1 unknown
    kProbability,  // 0..100 from the log-odds, -1 unknown
  };

  OccupancyMap() : OccupancyMap(Options()) {}
  explicit OccupancyMap(const Options& options);

  const Options& options() const { return options_; }
  double resolution() const { return options_.resolution; }

  CellIndex cellOf(double x, double y) const {
    return {static_cast<int>(std::floor(x * inv_resolution_)), static_cast<int>(std::floor(y * inv_resolution_))};
  }
  double logOdds(const CellIndex& c) const { return grid_.get(c); }
  bool occupied(const CellIndex& c) const { return grid_.get(c) > occupied_threshold_; }
  // True once any beam has updated the cell.
  bool observed(const CellIndex& c) const { return grid_.get(c) != 0.0f; }
  double probability(const CellIndex& c) const { return 1.0 / (1.0 + std::exp(-static_cast<double>(grid_.get(c)))); }

  // Adds a cloud whose base_link was at `pose` in the map. When `changes` is
  // given, every cell whose occupied state flipped, or whose log-odds
  // crossed a free_threshold below occupied_threshold, is appended to it (once).
  void insert(const PointCloud& cloud, const wheelchair_hw::Pose2D& pose, std::vector<CellChange>* changes = nullptr);

  // Adds one log-odds update to a cell (clamped); returns true when its
  // occupied state flipped or it crossed free_threshold.
  bool update(const CellIndex& c, double delta);

  // The observed part of the map as a nav_msgs-style grid (row 0 at the
  // lowest y), cropped to the observed cells plus `margin` cells.
  wheelchair_hw::OccupancyGrid toOccupancyGrid(Export mode = Export::kTrinary, int margin = 1) const;

  // Every occupied cell (for building a distance field from scratch).
  std::vector<CellIndex> occupiedCells() const;

  const TileGrid<float>& grid() const { return grid_; }
  std::size_t memoryBytes() const { return grid_.memoryBytes(); }

 private:
  // The clamped log-odds after adding delta to old, and whether that flips
  // the cell's state as update() reports it.
  float stepped(float old, double delta) const {
    return static_cast<float>(std::min(options_.max_log_odds, std::max(options_.min_log_odds, static_cast<double>(old) + delta)));
  }
  bool flips(float old, float now) const {
    if ((old > occupied_threshold_) != (now > occupied_threshold_)) return true;
    // With hysteresis, crossing the lower threshold counts too.
    return free_threshold_ < occupied_threshold_ && (old < free_threshold_) != (now < free_threshold_);
  }

  // Per-insert scratch: one mark per cell of the cloud's bounding box. Not
  // part of the map's value: copies start with none.
  struct Scratch {
    Scratch() = default;
    Scratch(const Scratch&) {}
    Scratch& operator=(const Scratch&) { return *this; }
    std::vector<uint8_t> marks;
    std::vector<double> ox, oy;            // sensor origins per group, in cells
    std::vector<double> ex, ey;            // endpoints, in cells
    std::vector<uint8_t> is_hit;
    std::vector<uint32_t> group_of;
  };

  Options options_;
  double inv_resolution_;
  float occupied_threshold_;
  float free_threshold_;
  TileGrid<float> grid_;
  Scratch scratch_;
};

}  // namespace slam_plugins
