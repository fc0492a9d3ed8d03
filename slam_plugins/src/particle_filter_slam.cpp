#include "slam_plugins/particle_filter_slam.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "slam_plugins/map_matcher_options.h"
#include "slam_plugins/random_stream.h"

namespace slam_plugins {

using wheelchair_hw::ConfigReader;
using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;

namespace {
// Stream keys besides the particle index (which is < 10000).
constexpr uint64_t kResamplingStream = 1ull << 32;
}  // namespace

ParticleFilterSlam::ParticleFilterSlam() : pool_(std::make_unique<WorkerPool>(1)) {}
ParticleFilterSlam::~ParticleFilterSlam() = default;

ParticleFilterSlam::Options ParticleFilterSlam::readOptions(const SlamConfig& config) {
  const ConfigReader r = config.backendReader();
  r.allowOnly(mapMatcherKeysAnd({"prior_sigma_xy", "prior_sigma_theta", "sigma_xy_per_m", "sigma_xy_per_rad",
                                 "sigma_theta_per_m", "sigma_theta_per_rad", "proposal", "proposal_scale",
                                 "likelihood_beams", "resample_threshold", "track_scans", "tracked_margin",
                                 "refine_ratio"}));
  Options o;
  readMapMatcherOptions(r, o);
  o.prior_sigma_xy = r.number("prior_sigma_xy", o.prior_sigma_xy);
  o.prior_sigma_theta = r.number("prior_sigma_theta", o.prior_sigma_theta);
  o.sigma_xy_per_m = r.number("sigma_xy_per_m", o.sigma_xy_per_m);
  o.sigma_xy_per_rad = r.number("sigma_xy_per_rad", o.sigma_xy_per_rad);
  o.sigma_theta_per_m = r.number("sigma_theta_per_m", o.sigma_theta_per_m);
  o.sigma_theta_per_rad = r.number("sigma_theta_per_rad", o.sigma_theta_per_rad);
  o.likelihood_beams = r.number("likelihood_beams", o.likelihood_beams);
  o.resample_threshold = r.number("resample_threshold", o.resample_threshold);
  o.proposal = r.text("proposal", o.proposal);
  o.proposal_scale = r.number("proposal_scale", o.proposal_scale);
  o.track_scans = r.boolean("track_scans", o.track_scans);
  o.tracked_margin = r.number("tracked_margin", o.tracked_margin);
  o.refine_ratio = r.number("refine_ratio", o.refine_ratio);

  checkMapMatcherOptions(r, o, config.options.resolution);
  if (!(o.prior_sigma_xy >= 0.0)) r.fail("prior_sigma_xy", "must be >= 0 (0: no prior)");
  if (!(o.prior_sigma_theta >= 0.0)) r.fail("prior_sigma_theta", "must be >= 0 (0: no prior)");
  if (!(o.sigma_xy_per_m >= 0.0)) r.fail("sigma_xy_per_m", "must be >= 0");
  if (!(o.sigma_xy_per_rad >= 0.0)) r.fail("sigma_xy_per_rad", "must be >= 0");
  if (!(o.sigma_theta_per_m >= 0.0)) r.fail("sigma_theta_per_m", "must be >= 0");
  if (!(o.sigma_theta_per_rad >= 0.0)) r.fail("sigma_theta_per_rad", "must be >= 0");
  if (o.proposal != "sample_then_match" && o.proposal != "match_then_sample") {
    r.fail("proposal", "must be sample_then_match or match_then_sample");
  }
  if (!(o.proposal_scale > 0.0)) r.fail("proposal_scale", "must be > 0");
  if (!(o.likelihood_beams > 0.0)) r.fail("likelihood_beams", "must be > 0");
  if (!(o.resample_threshold >= 0.0 && o.resample_threshold <= 1.0)) r.fail("resample_threshold", "must be in [0, 1]");
  if (!(o.tracked_margin >= 0.0 && o.tracked_margin < 1.0)) r.fail("tracked_margin", "must be in [0, 1)");
  if (!(o.refine_ratio >= 1.0)) r.fail("refine_ratio", "must be >= 1");
  return o;
}

void ParticleFilterSlam::configureBackend(const SlamConfig& config) {
  pf_options_ = readOptions(config);
  const Options& o = pf_options_;
  map_options_ = mapOptionsOf(o, options().resolution);
  ScanMatcher::Options s = matcherOptionsOf(o);
  s.start_margin = o.tracked_margin;
  s.refine_ratio = o.refine_ratio;
  matcher_ = ScanMatcher(s);
  if (!pool_ || pool_->threads() != options().threads) pool_ = std::make_unique<WorkerPool>(options().threads);
  seed_ = options().seed;
  particles_.clear();
  group_starts_.clear();
  identical_starts_.clear();
  best_ = 0;
  last_update_ = UpdateInfo();
  stats_ = Stats();
}

bool ParticleFilterSlam::matchAcceptable(const ScanMatcher::Result& r, const Pose2D& from) const {
  const Options& o = pf_options_;
  const Pose2D& p = r.pose;
  return r.points > 0 && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta) &&
         r.inlier_fraction >= o.min_inlier_fraction && std::hypot(p.x - from.x, p.y - from.y) <= o.max_correction &&
         std::fabs(wheelchair_hw::normalizeAngle(p.theta - from.theta)) <= o.max_rotation_correction;
}

ScanMatcher::Prior ParticleFilterSlam::priorAt(const Pose2D& pose) const {
  const Options& o = pf_options_;
  ScanMatcher::Prior prior;
  prior.pose = pose;
  const double k2 = o.loss_scale * o.loss_scale;
  if (o.prior_sigma_xy > 0.0) prior.information(0, 0) = prior.information(1, 1) = k2 / (o.prior_sigma_xy * o.prior_sigma_xy);
  if (o.prior_sigma_theta > 0.0) prior.information(2, 2) = k2 / (o.prior_sigma_theta * o.prior_sigma_theta);
  return prior;
}

void ParticleFilterSlam::start(const PointCloud& cloud, const Pose2D& pose) {
  Particle first;
  first.pose = pose;
  first.map = LikelihoodFieldMap(map_options_);
  first.map.insert(cloud, pose);
  first.path.push(pose);
  // Every particle starts as the same hypothesis: one map, shared.
  particles_.assign(static_cast<std::size_t>(options().particles), first);
  group_starts_.clear();
  identical_starts_.assign(1, 0);
  best_ = 0;
  ++stats_.inserts;
}

ParticleFilterSlam::MotionNoise ParticleFilterSlam::motionNoise(const Pose2D& delta) const {
  const Options& o = pf_options_;
  const double trans = std::hypot(delta.x, delta.y), rot = std::fabs(delta.theta);
  MotionNoise m;
  m.sigma_xy = o.sigma_xy_per_m * trans + o.sigma_xy_per_rad * rot;
  m.sigma_theta = o.sigma_theta_per_m * trans + o.sigma_theta_per_rad * rot;
  return m;
}

double ParticleFilterSlam::logLikelihood(const ScanMatcher::Result& m) const {
  const Options& o = pf_options_;
  const double n = std::max<double>(1.0, static_cast<double>(m.points));
  return -m.cost / (2.0 * o.loss_scale * o.loss_scale) * (o.likelihood_beams / n);
}

ScanMatcher::Result ParticleFilterSlam::matchFrom(const LikelihoodFieldMap& map, const Pose2D& start, bool has_second,
                                                  const Pose2D& second, bool& refused, Pose2D& from) const {
  const Options& o = pf_options_;
  const bool use_prior = o.prior_sigma_xy > 0.0 || o.prior_sigma_theta > 0.0;
  const ScanMatcher::Prior prior = priorAt(start);
  std::vector<Pose2D> starts{start};
  if (has_second) starts.push_back(second);
  ScanMatcher::Result m = matcher_.match(map.field(), points_, starts, use_prior ? &prior : nullptr);
  from = starts[static_cast<std::size_t>(m.start)];
  refused = !matchAcceptable(m, from);
  if (refused) {
    const int iterations = m.iterations;
    m = matcher_.evaluate(map.field(), points_, from);
    m.iterations = iterations;
  }
  return m;
}

void ParticleFilterSlam::sampleThenMatch(std::size_t i, const Pose2D& delta, Proposal& out) {
  Particle& p = particles_[i];  // each call writes its own particle only
  RandomStream rng(seed_, stats_.updates, i);
  // Motion: the odometry increment with noise that grows with the motion.
  // A lone particle has nothing to be weighed against: it follows the odometry
  // and the match (a plain scan-matching tracker) instead of a random draw.
  const MotionNoise noise = particles_.size() > 1 ? motionNoise(delta) : MotionNoise();
  // (Drawn θ, y, x: the order GCC evaluated the earlier one-expression draw in.)
  const double nt = rng.normal(noise.sigma_theta), ny = rng.normal(noise.sigma_xy), nx = rng.normal(noise.sigma_xy);
  const Pose2D noisy(delta.x + nx, delta.y + ny, delta.theta + nt);
  // The same draw on the tracked increment: the second start.
  const Pose2D tracked(tracked_delta_.x + nx, tracked_delta_.y + ny, tracked_delta_.theta + nt);
  // Proposal: the drawn pose refined by matching the scan to the particle's map.
  Pose2D from;
  const ScanMatcher::Result m = matchFrom(p.map, p.pose * noisy, has_tracked_, p.pose * tracked, out.refused, from);
  out.iterations = m.iterations;
  p.pose = m.pose;
  // Weight: the likelihood of the scan at that pose.
  p.log_weight += logLikelihood(m);
}

void ParticleFilterSlam::matchMode(std::size_t first, const Pose2D& delta, Proposal& out) const {
  const Particle& p = particles_[first];
  // The prediction: odometry's, or the tracked one when that fits the map better.
  Pose2D predicted;
  const ScanMatcher::Result m =
      matchFrom(p.map, p.pose * delta, has_tracked_, p.pose * tracked_delta_, out.refused, predicted);
  out.iterations = m.iterations;
  out.mode = m.pose;
  out.log_likelihood = logLikelihood(m);
  // The proposal: the motion model's Gaussian around the prediction times
  // the match's Gaussian around the mode (information form).
  const MotionNoise noise = motionNoise(delta);
  const double sxy = std::max(noise.sigma_xy, 1e-4), st = std::max(noise.sigma_theta, 1e-4);
  Eigen::Matrix3d motion_information = Eigen::Matrix3d::Zero();
  motion_information(0, 0) = motion_information(1, 1) = 1.0 / (sxy * sxy);
  motion_information(2, 2) = 1.0 / (st * st);
  Eigen::Matrix3d information = motion_information;
  Eigen::Vector3d mean(predicted.x, predicted.y, predicted.theta);
  const Eigen::Matrix3d scan_covariance = m.covariance * pf_options_.proposal_scale * pf_options_.proposal_scale;
  if (!out.refused && scan_covariance.allFinite() && scan_covariance.determinant() > 1e-30) {
    const Eigen::Matrix3d scan_information = scan_covariance.inverse();
    information += scan_information;
    // Mean = mode + Σ Ω_motion (prediction - mode), angles relative to the mode.
    const Eigen::Vector3d to_prediction(predicted.x - m.pose.x, predicted.y - m.pose.y,
                                        wheelchair_hw::normalizeAngle(predicted.theta - m.pose.theta));
    const Eigen::Vector3d shift = information.ldlt().solve(motion_information * to_prediction);
    mean = Eigen::Vector3d(m.pose.x, m.pose.y, m.pose.theta) + shift;
  }
  const Eigen::LLT<Eigen::Matrix3d> llt(information.inverse());
  out.mean = Pose2D(mean(0), mean(1), wheelchair_hw::normalizeAngle(mean(2)));
  out.sqrt_covariance = llt.info() == Eigen::Success ? Eigen::Matrix3d(llt.matrixL()) : Eigen::Matrix3d::Zero();
}

void ParticleFilterSlam::sampleFromMode(std::size_t i, const Proposal& mode) {
  Particle& p = particles_[i];
  p.log_weight += mode.log_likelihood;
  if (particles_.size() == 1) {  // a lone particle takes the proposal's mean
    p.pose = mode.mean;
    return;
  }
  RandomStream rng(seed_, stats_.updates, i);
  const Eigen::Vector3d e(rng.normal(), rng.normal(), rng.normal());
  const Eigen::Vector3d d = mode.sqrt_covariance * e;
  p.pose = Pose2D(mode.mean.x + d(0), mode.mean.y + d(1), wheelchair_hw::normalizeAngle(mode.mean.theta + d(2)));
}

double ParticleFilterSlam::normalizeWeights() {
  double max_log = -std::numeric_limits<double>::infinity();
  for (const Particle& p : particles_) max_log = std::max(max_log, p.log_weight);
  double sum = 0.0;
  for (Particle& p : particles_) {
    p.log_weight -= max_log;  // keeps the log weights near 0 between resamplings
    sum += std::exp(p.log_weight);
  }
  double sum_sq = 0.0;
  for (const Particle& p : particles_) {
    const double w = std::exp(p.log_weight) / sum;
    sum_sq += w * w;
  }
  return sum_sq > 0.0 ? 1.0 / sum_sq : 0.0;
}

void ParticleFilterSlam::resample() {
  const std::size_t n = particles_.size();
  std::vector<double> w(n);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += (w[i] = std::exp(particles_[i].log_weight));
  // Systematic resampling: one uniform offset, n equally spaced pointers.
  RandomStream rng(seed_, stats_.updates, kResamplingStream);
  const double step = sum / static_cast<double>(n);
  double pointer = rng.uniform() * step, cumulative = w[0];
  std::vector<std::size_t> copies(n, 0);
  std::size_t i = 0;
  for (std::size_t k = 0; k < n; ++k) {
    while (pointer > cumulative && i + 1 < n) cumulative += w[++i];
    ++copies[i];
    pointer += step;
  }
  // The best particle always survives: its weight is at least the mean.
  std::vector<Particle> next;
  next.reserve(n);
  group_starts_.clear();
  std::size_t new_best = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (copies[j] == 0) continue;
    if (j == best_) new_best = next.size();
    group_starts_.push_back(next.size());
    for (std::size_t c = 1; c < copies[j]; ++c) next.push_back(particles_[j]);
    next.push_back(std::move(particles_[j]));
  }
  if (copies[best_] == 0) new_best = 0;  // (cannot happen; for safety)
  for (Particle& p : next) p.log_weight = 0.0;
  particles_.swap(next);
  best_ = new_best;
  ++stats_.resamplings;
}

// Inserts the scan into every particle's map and appends its pose to its path.
void ParticleFilterSlam::insertScan(const PointCloud& cloud) {
  const std::size_t n = particles_.size();
  // Copies of one parent have the same pose and map: insert once, share the result.
  std::vector<std::size_t> starts = group_starts_;
  if (starts.empty()) {
    starts.resize(n);
    for (std::size_t i = 0; i < n; ++i) starts[i] = i;
  }
  starts.push_back(n);
  const std::size_t groups = starts.size() - 1;
  // The other members drop their map first, so that the one inserting holds
  // the tiles alone and need not clone them.
  for (std::size_t g = 0; g < groups; ++g) {
    for (std::size_t i = starts[g] + 1; i < starts[g + 1]; ++i) particles_[i].map = LikelihoodFieldMap(map_options_);
  }
  flips_.assign(groups, 0);
  pool_->run(groups, [&](std::size_t g) {
    Particle& p = particles_[starts[g]];
    flips_[g] = p.map.insert(cloud, p.pose);
  });
  for (std::size_t f : flips_) stats_.cell_flips += f;
  for (std::size_t g = 0; g < groups; ++g) {
    Particle& first = particles_[starts[g]];
    first.path.push(first.pose);
    for (std::size_t i = starts[g] + 1; i < starts[g + 1]; ++i) {
      particles_[i].map = first.map;
      particles_[i].path = first.path;
    }
  }
  stats_.inserts += groups;
  last_update_.inserted = groups;
  identical_starts_ = group_starts_;  // until they move at the next update
}

Pose2D ParticleFilterSlam::integrate(const PointCloud& cloud, const Pose2D& predicted, const Pose2D& odometry) {
  last_update_ = UpdateInfo();
  if (particles_.empty()) {
    start(cloud, predicted);
    ++stats_.updates;
    last_update_.update = stats_.updates;
    last_update_.neff = static_cast<double>(particles_.size());
    last_update_.inserted = 1;
    last_odometry_ = odometry;
    last_estimate_ = predicted;
    return predicted;
  }
  // The motion since the last integration: odometry's, which the motion model
  // describes; a lone particle (a plain tracker) and the mode without odometry
  // take the tracked motion instead (corrected by matching the scans between).
  const bool tracked = (pf_options_.track_scans && particles_.size() == 1) || !options().use_odometry;
  const Pose2D delta = tracked ? last_estimate_.between(predicted) : last_odometry_.between(odometry);
  // The tracked increment as a second start of the matches: odometry can be
  // off by more than the matcher's basin over one integration, the scans
  // tracked one by one since the last integration rarely are.
  has_tracked_ = pf_options_.track_scans && !tracked;
  tracked_delta_ = has_tracked_ ? last_estimate_.between(predicted) : delta;
  ScanMatcher::collectPoints(cloud, pf_options_.point_spacing, static_cast<std::size_t>(pf_options_.max_points),
                             points_);

  const std::size_t n = particles_.size();
  if (pf_options_.proposal == "sample_then_match") {
    // Every particle draws its motion and matches from there (in parallel:
    // each writes its own particle).
    proposals_.assign(n, Proposal());
    pool_->run(n, [&](std::size_t i) { sampleThenMatch(i, delta, proposals_[i]); });
  } else {
    // One match per set of identical particles (copies of one parent not
    // moved since), then every particle draws from the Gaussian proposal.
    std::vector<std::size_t> starts = identical_starts_;
    if (starts.empty()) {
      starts.resize(n);
      for (std::size_t i = 0; i < n; ++i) starts[i] = i;
    }
    starts.push_back(n);
    const std::size_t sets = starts.size() - 1;
    proposals_.assign(sets, Proposal());
    pool_->run(sets, [&](std::size_t g) { matchMode(starts[g], delta, proposals_[g]); });
    for (std::size_t g = 0; g < sets; ++g) {
      for (std::size_t i = starts[g]; i < starts[g + 1]; ++i) sampleFromMode(i, proposals_[g]);
    }
  }
  for (const Proposal& p : proposals_) {
    last_update_.refused += p.refused ? 1 : 0;
    stats_.match_iterations += static_cast<uint64_t>(p.iterations);
  }
  stats_.matches += proposals_.size();
  stats_.refused += static_cast<uint64_t>(last_update_.refused);

  const double neff = normalizeWeights();
  best_ = 0;
  for (std::size_t i = 1; i < n; ++i) {
    if (particles_[i].log_weight > particles_[best_].log_weight) best_ = i;
  }
  last_update_.neff = neff;
  group_starts_.clear();
  if (neff < pf_options_.resample_threshold * static_cast<double>(n)) {
    resample();
    last_update_.resampled = true;
  }
  insertScan(cloud);  // and extends the paths

  ++stats_.updates;
  last_update_.update = stats_.updates;
  last_update_.best = best_;
  last_odometry_ = odometry;
  last_estimate_ = particles_[best_].pose;
  return last_estimate_;
}

Pose2D ParticleFilterSlam::track(const PointCloud& cloud, const Pose2D& predicted, const Pose2D&) {
  const bool match = pf_options_.track_scans || !options().use_odometry;
  if (!match || particles_.empty()) return predicted;
  ScanMatcher::collectPoints(cloud, pf_options_.point_spacing, static_cast<std::size_t>(pf_options_.max_points),
                             points_);
  const bool use_prior = pf_options_.prior_sigma_xy > 0.0 || pf_options_.prior_sigma_theta > 0.0;
  const ScanMatcher::Prior prior = priorAt(predicted);
  const ScanMatcher::Result m =
      matcher_.match(particles_[best_].map.field(), points_, predicted, use_prior ? &prior : nullptr);
  return matchAcceptable(m, predicted) ? m.pose : predicted;
}

std::vector<Pose2D> ParticleFilterSlam::revisedKeyframes() const {
  if (particles_.empty()) return onlineKeyframes();
  return particles_[best_].path.poses();
}

OccupancyGrid ParticleFilterSlam::map() const {
  if (particles_.empty()) return OccupancyGrid(0, 0, options().resolution, 0.0, 0.0);
  return particles_[best_].map.toOccupancyGrid(mapExportOf(pf_options_.map_export));
}

uint64_t ParticleFilterSlam::memoryBytes() const {
  std::size_t bytes = sizeof(*this) + points_.capacity() * sizeof(wheelchair_hw::Point2D);
  std::vector<const ParticlePath*> paths;
  paths.reserve(particles_.size());
  for (const Particle& p : particles_) {
    bytes += sizeof(Particle) + p.map.memoryBytes();  // shared tiles are split among their holders
    paths.push_back(&p.path);
  }
  bytes += ParticlePath::countNodes(paths) * ParticlePath::kNodeBytes;
  return bytes;
}

}  // namespace slam_plugins
