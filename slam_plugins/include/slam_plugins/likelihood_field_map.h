#pragma once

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
// incremental update). Copies are cheap and share all unchanged tiles, so a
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
    field_.apply(changes_);
    field_.update();
    const std::size_t n = changes_.size();
    changes_.clear();  // so that copies do not carry it
    return n;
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
