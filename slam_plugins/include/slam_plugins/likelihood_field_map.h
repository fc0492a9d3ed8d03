#pragma once

#include <cmath>
#include <vector>

#include "slam_plugins/distance_field.h"
#include "slam_plugins/occupancy_map.h"
#include "slam_plugins/point_cloud.h"
#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_hw/pose2d.h"

namespace slam_plugins {

// The map every likelihood-field style backend needs: a log-odds
// OccupancyMap and the DistanceField over its occupied cells, kept in step
// (each insert feeds the cells whose occupied state flipped to the field's
// incremental update). With OccupancyMap::Options::free_threshold below
// occupied_threshold, a cell stays an obstacle of the field until its
// log-odds fall below free_threshold. Copies are cheap and share all unchanged tiles, so a
// particle filter can hold one per particle.
class LikelihoodFieldMap {
 public:
  struct Options {
    OccupancyMap::Options occupancy;
    double max_distance = 1.0;  // m, distance field bound
  };

  LikelihoodFieldMap() : LikelihoodFieldMap(Options()) {}
  explicit LikelihoodFieldMap(const Options& options)
      : occupancy_(options.occupancy), field_(DistanceField::Options{options.occupancy.resolution, options.max_distance}) {}

  // Inserts a cloud seen from base_link at `pose` and brings the distance
  // field up to date. Returns the number of cells whose state flipped.
  std::size_t insert(const PointCloud& cloud, const wheelchair_hw::Pose2D& pose) {
    changes_.clear();
    occupancy_.insert(cloud, pose, &changes_);
    // A cell becomes an obstacle above occupied_threshold and stops being
    // one below free_threshold (hysteresis: fewer wavefronts from cells at
    // the edge of a wall that flicker).
    const float free_threshold = static_cast<float>(occupancy_.options().free_threshold);
    for (const CellChange& c : changes_) {
      if (c.occupied) {
        field_.addObstacle(c.cell);
      } else if (c.log_odds < free_threshold) {
        field_.removeObstacle(c.cell);
      }
    }
    field_.update();
    const std::size_t n = changes_.size();
    changes_.clear();  // so that copies do not carry it
    return n;
  }

  // Share of `points` (in base_link, seen from `pose`) that land in space the
  // map knows to be free: cells with log-odds below free_log_odds that lie
  // farther than clearance (m) from every obstacle. Returns in unknown space
  // are new territory, returns near walls fit; returns in known free space
  // contradict the map, so a high share means the pose (or the world) is
  // wrong. 0 for no points.
  double conflictFraction(const std::vector<wheelchair_hw::Point2D>& points, const wheelchair_hw::Pose2D& pose,
                          double free_log_odds = -1.0, double clearance = 0.2) const {
    if (points.empty()) return 0.0;
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    std::size_t conflicts = 0;
    for (const auto& p : points) {
      const double x = pose.x + c * p.x - s * p.y, y = pose.y + s * p.x + c * p.y;
      const CellIndex cell = occupancy_.cellOf(x, y);
      if (occupancy_.logOdds(cell) < free_log_odds && field_.distance(cell) > clearance) ++conflicts;
    }
    return static_cast<double>(conflicts) / static_cast<double>(points.size());
  }

  const OccupancyMap& occupancy() const { return occupancy_; }
  const DistanceField& field() const { return field_; }
  double resolution() const { return occupancy_.resolution(); }
  bool empty() const { return occupancy_.grid().empty(); }

  wheelchair_hw::OccupancyGrid toOccupancyGrid(OccupancyMap::Export mode = OccupancyMap::Export::kTrinary) const {
    return occupancy_.toOccupancyGrid(mode);
  }
  std::size_t memoryBytes() const { return occupancy_.memoryBytes() + field_.memoryBytes(); }

 private:
  OccupancyMap occupancy_;
  DistanceField field_;
  std::vector<CellChange> changes_;  // scratch
};

}  // namespace slam_plugins
