#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include "slam_plugins/likelihood_field_map.h"
#include "slam_plugins/occupancy_map.h"
#include "slam_plugins/scan_matcher.h"
#include "wheelchair_hw/config_reader.h"

namespace slam_plugins {

// The keys every likelihood-field backend shares (likelihood_field,
// particle_filter, graph): the log-odds occupancy map, its distance field and
// the scan matcher. Each backend's Options derives from it (and may change
// its defaults in its constructor).
struct MapMatcherOptions {
  // Occupancy (log-odds) updates.
  double hit = 0.85;
  double miss = -0.4;
  double min_log_odds = -2.0;
  double max_log_odds = 3.5;
  double occupied_threshold = 0.0;
  double max_free_range = 0.0;  // m; beams without a return clear this far (0: their full length)
  // Distance field bound (m): the reach of the scan matcher.
  double max_distance = 1.0;
  // Scan matcher.
  std::string loss = "cauchy";  // squared | huber | cauchy | tukey
  double loss_scale = 0.05;     // m
  int max_iterations = 20;
  double inlier_distance = 0.1;  // m
  // Returns thinned to this spacing (m) and count before matching; 0: all.
  double point_spacing = 0.0;
  int max_points = 0;
  // A match with fewer inliers than this share, or one that moves its start
  // further than max_correction (m) / max_rotation_correction (rad), is refused.
  double min_inlier_fraction = 0.3;
  double max_correction = 0.5;
  double max_rotation_correction = 0.5;
  // How map() exports the grid: trinary (0 / 100 / -1) or probability.
  std::string map_export = "trinary";
};

// The shared keys followed by a backend's own, for ConfigReader::allowOnly.
std::vector<const char*> mapMatcherKeysAnd(std::initializer_list<const char*> own);
void readMapMatcherOptions(const wheelchair_hw::ConfigReader& r, MapMatcherOptions& o);
// Fails (ConfigError naming the key) on a bad value of a shared key;
// `resolution` is the map's cell size (m).
void checkMapMatcherOptions(const wheelchair_hw::ConfigReader& r, const MapMatcherOptions& o, double resolution);

// The map's options from the shared keys (cells of `resolution` m).
LikelihoodFieldMap::Options mapOptionsOf(const MapMatcherOptions& o, double resolution);
// The scan matcher's options from the shared keys; the rest keep their defaults.
ScanMatcher::Options matcherOptionsOf(const MapMatcherOptions& o);
// How map() exports the grid (map_export, checked).
OccupancyMap::Export mapExportOf(const std::string& map_export);

}  // namespace slam_plugins
