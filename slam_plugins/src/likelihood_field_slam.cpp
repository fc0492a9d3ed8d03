#include "slam_plugins/likelihood_field_slam.h"
#include "slam_plugins/map_matcher_options.h"

#include <cmath>

namespace slam_plugins {

using wheelchair_hw::ConfigReader;
using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;

LikelihoodFieldSlam::Options LikelihoodFieldSlam::readOptions(const SlamConfig& config) {
  const ConfigReader r = config.backendReader();
  r.allowOnly(mapMatcherKeysAnd({"free_threshold", "translation_tolerance", "rotation_tolerance", "rotation_search",
                                 "rotation_search_step", "search_skip_score", "constant_velocity",
                                 "velocity_fallback_drop", "constant_velocity_margin", "refine_ratio", "track_scans",
                                 "odometry_sigma_xy", "odometry_sigma_xy_per_m", "odometry_sigma_theta",
                                 "odometry_sigma_theta_per_rad"}));
  Options o;
  readMapMatcherOptions(r, o);
  o.free_threshold = r.number("free_threshold", o.free_threshold);
  o.translation_tolerance = r.number("translation_tolerance", o.translation_tolerance);
  o.rotation_tolerance = r.number("rotation_tolerance", o.rotation_tolerance);
  o.rotation_search = r.number("rotation_search", o.rotation_search);
  o.rotation_search_step = r.number("rotation_search_step", o.rotation_search_step);
  o.search_skip_score = r.number("search_skip_score", o.search_skip_score);
  o.constant_velocity = r.text("constant_velocity", o.constant_velocity);
  o.velocity_fallback_drop = r.number("velocity_fallback_drop", o.velocity_fallback_drop);
  o.constant_velocity_margin = r.number("constant_velocity_margin", o.constant_velocity_margin);
  o.refine_ratio = r.number("refine_ratio", o.refine_ratio);
  o.track_scans = r.boolean("track_scans", o.track_scans);
  o.odometry_sigma_xy = r.number("odometry_sigma_xy", o.odometry_sigma_xy);
  o.odometry_sigma_xy_per_m = r.number("odometry_sigma_xy_per_m", o.odometry_sigma_xy_per_m);
  o.odometry_sigma_theta = r.number("odometry_sigma_theta", o.odometry_sigma_theta);
  o.odometry_sigma_theta_per_rad = r.number("odometry_sigma_theta_per_rad", o.odometry_sigma_theta_per_rad);

  checkMapMatcherOptions(r, o, config.options.resolution);
  if (!(o.free_threshold <= o.occupied_threshold && o.free_threshold > o.min_log_odds)) {
    r.fail("free_threshold", "must be in (min_log_odds, occupied_threshold]");
  }
  if (!(o.translation_tolerance > 0.0)) r.fail("translation_tolerance", "must be > 0");
  if (!(o.rotation_tolerance > 0.0)) r.fail("rotation_tolerance", "must be > 0");
  if (!(o.rotation_search >= 0.0 && o.rotation_search <= M_PI)) r.fail("rotation_search", "must be in [0, pi]");
  if (!(o.rotation_search_step > 0.0)) r.fail("rotation_search_step", "must be > 0");
  if (!(o.search_skip_score >= 0.0 && o.search_skip_score <= 1.0)) r.fail("search_skip_score", "must be in [0, 1]");
  if (!(o.refine_ratio >= 1.0)) r.fail("refine_ratio", "must be >= 1");
  if (o.constant_velocity != "fallback" && o.constant_velocity != "always" && o.constant_velocity != "off") {
    r.fail("constant_velocity", "must be fallback, always or off");
  }
  if (!(o.velocity_fallback_drop >= 0.0 && o.velocity_fallback_drop <= 1.0)) {
    r.fail("velocity_fallback_drop", "must be in [0, 1]");
  }
  if (!(o.constant_velocity_margin >= 0.0 && o.constant_velocity_margin < 1.0)) {
    r.fail("constant_velocity_margin", "must be in [0, 1)");
  }
  if (!(o.odometry_sigma_xy >= 0.0)) r.fail("odometry_sigma_xy", "must be >= 0 (0: no prior)");
  if (!(o.odometry_sigma_xy_per_m >= 0.0)) r.fail("odometry_sigma_xy_per_m", "must be >= 0");
  if (!(o.odometry_sigma_theta >= 0.0)) r.fail("odometry_sigma_theta", "must be >= 0 (0: no prior)");
  if (!(o.odometry_sigma_theta_per_rad >= 0.0)) r.fail("odometry_sigma_theta_per_rad", "must be >= 0");
  return o;
}

void LikelihoodFieldSlam::configureBackend(const SlamConfig& config) {
  lf_options_ = readOptions(config);
  const Options& o = lf_options_;
  LikelihoodFieldMap::Options m = mapOptionsOf(o, options().resolution);
  m.occupancy.free_threshold = o.free_threshold;
  map_ = LikelihoodFieldMap(m);
  ScanMatcher::Options s = matcherOptionsOf(o);
  s.translation_tolerance = o.translation_tolerance;
  s.rotation_tolerance = o.rotation_tolerance;
  s.rotation_search = o.rotation_search;
  s.rotation_search_step = o.rotation_search_step;
  s.start_margin = o.constant_velocity_margin;
  s.refine_ratio = o.refine_ratio;
  s.search_skip_score = o.search_skip_score;
  matcher_ = ScanMatcher(s);
  stats_ = Stats();
  recent_.clear();
  inlier_average_ = -1.0;
}

namespace {
constexpr std::size_t kRecent = 32;
constexpr double kMinVelocitySpan = 0.1;  // s
constexpr double kMaxVelocitySpan = 1.0;  // s
}  // namespace

void LikelihoodFieldSlam::remember(double stamp, const Pose2D& pose) {
  if (!recent_.empty() && stamp <= recent_.back().stamp) {
    recent_.back().pose = pose;  // the same scan again (track, then integrate)
    return;
  }
  if (recent_.size() == kRecent) recent_.erase(recent_.begin());
  recent_.push_back({stamp, pose});
}

bool LikelihoodFieldSlam::velocityPrediction(double stamp, Pose2D& out) const {
  if (recent_.size() < 2) return false;
  const Recent& last = recent_.back();
  // The newest earlier estimate at least kMinVelocitySpan older than the last.
  for (std::size_t i = recent_.size() - 1; i-- > 0;) {
    const double span = last.stamp - recent_[i].stamp;
    if (span < kMinVelocitySpan) continue;
    if (span > kMaxVelocitySpan) return false;
    const Pose2D motion = recent_[i].pose.between(last.pose);
    const double k = (stamp - last.stamp) / span;
    if (!(k >= 0.0 && k <= 10.0)) return false;
    out = last.pose * Pose2D(motion.x * k, motion.y * k, motion.theta * k);
    return true;
  }
  return false;
}

Pose2D LikelihoodFieldSlam::matchCloud(const PointCloud& cloud, const Pose2D& predicted) {
  const Options& o = lf_options_;
  ScanMatcher::collectPoints(cloud, o.point_spacing, static_cast<std::size_t>(o.max_points), points_);
  ScanMatcher::Prior prior;
  const bool use_prior = options().use_odometry && (o.odometry_sigma_xy > 0.0 || o.odometry_sigma_theta > 0.0);
  if (use_prior) {
    // The odometry motion since the previous estimate sets the prior's width.
    const Pose2D motion = pose().between(predicted);
    const double k2 = o.loss_scale * o.loss_scale;
    prior.pose = predicted;
    if (o.odometry_sigma_xy > 0.0) {
      const double s = o.odometry_sigma_xy + o.odometry_sigma_xy_per_m * std::hypot(motion.x, motion.y);
      prior.information(0, 0) = prior.information(1, 1) = k2 / (s * s);
    }
    if (o.odometry_sigma_theta > 0.0) {
      const double s = o.odometry_sigma_theta + o.odometry_sigma_theta_per_rad * std::fabs(motion.theta);
      prior.information(2, 2) = k2 / (s * s);
    }
  }
  const ScanMatcher::Prior* prior_ptr = use_prior ? &prior : nullptr;
  starts_.assign(1, predicted);
  Pose2D velocity;
  const bool have_velocity = o.constant_velocity != "off" && velocityPrediction(cloud.stamp, velocity);
  if (have_velocity && !options().use_odometry) {
    // Without odometry the constant-velocity motion is the prediction; standing still the alternative.
    starts_.insert(starts_.begin(), velocity);
  } else if (have_velocity && o.constant_velocity == "always") {
    starts_.push_back(velocity);
  }
  last_match_ = matcher_.match(map_.field(), points_, starts_, prior_ptr);
  stats_.iterations += static_cast<uint64_t>(last_match_.iterations);
  if (have_velocity && options().use_odometry && o.constant_velocity == "fallback" && inlier_average_ >= 0.0 &&
      last_match_.inlier_fraction < inlier_average_ - o.velocity_fallback_drop) {
    // The odometry start fits worse than usual: try the constant-velocity one too.
    ScanMatcher::Result other = matcher_.match(map_.field(), points_, velocity, prior_ptr);
    stats_.iterations += static_cast<uint64_t>(other.iterations);
    ++stats_.velocity_fallbacks;
    starts_.push_back(velocity);
    if (other.cost < last_match_.cost) {
      other.start = 1;
      last_match_ = other;
    }
  }
  ++stats_.matches;
  const Pose2D& p = last_match_.pose;
  const Pose2D& start = starts_[static_cast<std::size_t>(last_match_.start)];
  const bool ok = last_match_.points > 0 && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta) &&
                  last_match_.inlier_fraction >= o.min_inlier_fraction &&
                  std::hypot(p.x - start.x, p.y - start.y) <= o.max_correction &&
                  std::fabs(wheelchair_hw::normalizeAngle(p.theta - start.theta)) <= o.max_rotation_correction;
  if (!ok) {
    ++stats_.refused;
    return predicted;
  }
  inlier_average_ = inlier_average_ < 0.0 ? last_match_.inlier_fraction
                                          : 0.95 * inlier_average_ + 0.05 * last_match_.inlier_fraction;
  return p;
}

Pose2D LikelihoodFieldSlam::integrate(const PointCloud& cloud, const Pose2D& predicted, const Pose2D&) {
  const Pose2D pose = map_.empty() ? predicted : matchCloud(cloud, predicted);
  last_conflict_ = map_.empty() ? 0.0 : map_.conflictFraction(points_, pose);
  stats_.cell_changes += map_.insert(cloud, pose);
  remember(cloud.stamp, pose);
  return pose;
}

Pose2D LikelihoodFieldSlam::track(const PointCloud& cloud, const Pose2D& predicted, const Pose2D&) {
  if (!lf_options_.track_scans || map_.empty()) return predicted;
  const Pose2D pose = matchCloud(cloud, predicted);
  remember(cloud.stamp, pose);
  return pose;
}

OccupancyGrid LikelihoodFieldSlam::map() const {
  return map_.toOccupancyGrid(mapExportOf(lf_options_.map_export));
}

uint64_t LikelihoodFieldSlam::memoryBytes() const {
  return map_.memoryBytes() + points_.capacity() * sizeof(wheelchair_hw::Point2D);
}

}  // namespace slam_plugins
