#include "slam_plugins/map_matcher_options.h"

#include "slam_plugins/robust_loss.h"

namespace slam_plugins {

std::vector<const char*> mapMatcherKeysAnd(std::initializer_list<const char*> own) {
  std::vector<const char*> keys = {"hit", "miss", "min_log_odds", "max_log_odds", "occupied_threshold",
                                   "max_free_range", "max_distance", "loss", "loss_scale", "max_iterations",
                                   "inlier_distance", "point_spacing", "max_points", "min_inlier_fraction",
                                   "max_correction", "max_rotation_correction", "map_export"};
  keys.insert(keys.end(), own.begin(), own.end());
  return keys;
}

void readMapMatcherOptions(const wheelchair_hw::ConfigReader& r, MapMatcherOptions& o) {
  o.hit = r.number("hit", o.hit);
  o.miss = r.number("miss", o.miss);
  o.min_log_odds = r.number("min_log_odds", o.min_log_odds);
  o.max_log_odds = r.number("max_log_odds", o.max_log_odds);
  o.occupied_threshold = r.number("occupied_threshold", o.occupied_threshold);
  o.max_free_range = r.number("max_free_range", o.max_free_range);
  o.max_distance = r.number("max_distance", o.max_distance);
  o.loss = r.text("loss", o.loss);
  o.loss_scale = r.number("loss_scale", o.loss_scale);
  o.max_iterations = r.integer("max_iterations", o.max_iterations);
  o.inlier_distance = r.number("inlier_distance", o.inlier_distance);
  o.point_spacing = r.number("point_spacing", o.point_spacing);
  o.max_points = r.integer("max_points", o.max_points);
  o.min_inlier_fraction = r.number("min_inlier_fraction", o.min_inlier_fraction);
  o.max_correction = r.number("max_correction", o.max_correction);
  o.max_rotation_correction = r.number("max_rotation_correction", o.max_rotation_correction);
  o.map_export = r.text("map_export", o.map_export);
}

void checkMapMatcherOptions(const wheelchair_hw::ConfigReader& r, const MapMatcherOptions& o, double resolution) {
  if (!(o.hit > 0.0)) r.fail("hit", "must be > 0");
  if (!(o.miss < 0.0)) r.fail("miss", "must be < 0");
  if (!(o.min_log_odds < 0.0)) r.fail("min_log_odds", "must be < 0");
  if (!(o.max_log_odds > 0.0)) r.fail("max_log_odds", "must be > 0");
  if (!(o.occupied_threshold >= 0.0 && o.occupied_threshold < o.max_log_odds)) {
    r.fail("occupied_threshold", "must be in [0, max_log_odds)");
  }
  if (!(o.max_free_range >= 0.0)) r.fail("max_free_range", "must be >= 0");
  if (!(o.max_distance >= resolution && o.max_distance <= 126.0 * resolution)) {
    r.fail("max_distance", "must be 1 to 126 cells of the map resolution");
  }
  RobustLoss::Kind kind;
  if (!RobustLoss::parse(o.loss, kind)) r.fail("loss", "must be squared, huber, cauchy or tukey");
  if (!(o.loss_scale > 0.0)) r.fail("loss_scale", "must be > 0");
  if (o.max_iterations < 1 || o.max_iterations > 1000) r.fail("max_iterations", "must be in [1, 1000]");
  if (!(o.inlier_distance > 0.0)) r.fail("inlier_distance", "must be > 0");
  if (!(o.point_spacing >= 0.0)) r.fail("point_spacing", "must be >= 0");
  if (o.max_points < 0) r.fail("max_points", "must be >= 0");
  if (!(o.min_inlier_fraction >= 0.0 && o.min_inlier_fraction <= 1.0)) r.fail("min_inlier_fraction", "must be in [0, 1]");
  if (!(o.max_correction > 0.0)) r.fail("max_correction", "must be > 0");
  if (!(o.max_rotation_correction > 0.0)) r.fail("max_rotation_correction", "must be > 0");
  if (o.map_export != "trinary" && o.map_export != "probability") r.fail("map_export", "must be trinary or probability");
}

LikelihoodFieldMap::Options mapOptionsOf(const MapMatcherOptions& o, double resolution) {
  LikelihoodFieldMap::Options m;
  m.occupancy.resolution = resolution;
  m.occupancy.hit = o.hit;
  m.occupancy.miss = o.miss;
  m.occupancy.min_log_odds = o.min_log_odds;
  m.occupancy.max_log_odds = o.max_log_odds;
  m.occupancy.occupied_threshold = o.occupied_threshold;
  m.occupancy.max_free_range = o.max_free_range;
  m.max_distance = o.max_distance;
  return m;
}

ScanMatcher::Options matcherOptionsOf(const MapMatcherOptions& o) {
  ScanMatcher::Options s;
  RobustLoss::parse(o.loss, s.loss.kind);
  s.loss.scale = o.loss_scale;
  s.max_iterations = o.max_iterations;
  s.inlier_distance = o.inlier_distance;
  return s;
}

OccupancyMap::Export mapExportOf(const std::string& map_export) {
  return map_export == "probability" ? OccupancyMap::Export::kProbability : OccupancyMap::Export::kTrinary;
}

}  // namespace slam_plugins
