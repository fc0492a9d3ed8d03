#include "slam_plugins/graph_slam.h"

#include "slam_plugins/map_matcher_options.h"
#include <algorithm>
#include <chrono>
#include <cmath>

namespace slam_plugins {

using wheelchair_hw::ConfigReader;
using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;

namespace {
double secondsSince(const std::chrono::steady_clock::time_point& t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

GraphSlam::Options GraphSlam::readOptions(const SlamConfig& config) {
  const ConfigReader r = config.backendReader();
  r.allowOnly(mapMatcherKeysAnd({"submap_scans", "track_scans", "prior_sigma_xy", "prior_sigma_theta",
                                 "local_search", "local_search_trigger", "local_search_linear_window",
                                 "local_search_angular_window", "local_search_linear_step",
                                 "local_search_angular_step", "local_search_sigma", "local_search_point_spacing",
                                 "stationary_tolerance", "loop_closure", "loop_max_distance", "loop_linear_window",
                                 "loop_angular_window", "loop_angular_step", "loop_step_range", "loop_min_score",
                                 "loop_score_sigma", "loop_levels", "loop_sampling", "loop_point_spacing",
                                 "loop_max_points", "loop_min_inlier_fraction", "loop_max_refinement",
                                 "loop_grid_cache", "loop_track_nodes", "loop_track_linear_window",
                                 "loop_track_angular_window", "sequential_sigma_xy", "sequential_sigma_theta",
                                 "submap_sigma_xy", "submap_sigma_theta", "loop_sigma_xy", "loop_sigma_theta",
                                 "loop_loss", "loop_loss_scale", "optimize_every", "optimizer_iterations",
                                 "final_iterations"}));
  Options o;
  o.submap_scans = r.integer("submap_scans", o.submap_scans);
  readMapMatcherOptions(r, o);
  o.track_scans = r.boolean("track_scans", o.track_scans);
  o.prior_sigma_xy = r.number("prior_sigma_xy", o.prior_sigma_xy);
  o.prior_sigma_theta = r.number("prior_sigma_theta", o.prior_sigma_theta);
  o.local_search = r.text("local_search", o.local_search);
  o.local_search_trigger = r.number("local_search_trigger", o.local_search_trigger);
  o.local_search_linear_window = r.number("local_search_linear_window", o.local_search_linear_window);
  o.local_search_angular_window = r.number("local_search_angular_window", o.local_search_angular_window);
  o.local_search_linear_step = r.number("local_search_linear_step", o.local_search_linear_step);
  o.local_search_angular_step = r.number("local_search_angular_step", o.local_search_angular_step);
  o.local_search_sigma = r.number("local_search_sigma", o.local_search_sigma);
  o.local_search_point_spacing = r.number("local_search_point_spacing", o.local_search_point_spacing);
  o.stationary_tolerance = r.number("stationary_tolerance", o.stationary_tolerance);
  o.loop_closure = r.boolean("loop_closure", o.loop_closure);
  o.loop_max_distance = r.number("loop_max_distance", o.loop_max_distance);
  o.loop_linear_window = r.number("loop_linear_window", o.loop_linear_window);
  o.loop_angular_window = r.number("loop_angular_window", o.loop_angular_window);
  o.loop_angular_step = r.number("loop_angular_step", o.loop_angular_step);
  o.loop_step_range = r.number("loop_step_range", o.loop_step_range);
  o.loop_min_score = r.number("loop_min_score", o.loop_min_score);
  o.loop_score_sigma = r.number("loop_score_sigma", o.loop_score_sigma);
  o.loop_levels = r.integer("loop_levels", o.loop_levels);
  o.loop_sampling = r.number("loop_sampling", o.loop_sampling);
  o.loop_point_spacing = r.number("loop_point_spacing", o.loop_point_spacing);
  o.loop_max_points = r.integer("loop_max_points", o.loop_max_points);
  o.loop_min_inlier_fraction = r.number("loop_min_inlier_fraction", o.loop_min_inlier_fraction);
  o.loop_max_refinement = r.number("loop_max_refinement", o.loop_max_refinement);
  o.loop_grid_cache = r.integer("loop_grid_cache", o.loop_grid_cache);
  o.loop_track_nodes = r.integer("loop_track_nodes", o.loop_track_nodes);
  o.loop_track_linear_window = r.number("loop_track_linear_window", o.loop_track_linear_window);
  o.loop_track_angular_window = r.number("loop_track_angular_window", o.loop_track_angular_window);
  o.sequential_sigma_xy = r.number("sequential_sigma_xy", o.sequential_sigma_xy);
  o.sequential_sigma_theta = r.number("sequential_sigma_theta", o.sequential_sigma_theta);
  o.submap_sigma_xy = r.number("submap_sigma_xy", o.submap_sigma_xy);
  o.submap_sigma_theta = r.number("submap_sigma_theta", o.submap_sigma_theta);
  o.loop_sigma_xy = r.number("loop_sigma_xy", o.loop_sigma_xy);
  o.loop_sigma_theta = r.number("loop_sigma_theta", o.loop_sigma_theta);
  o.loop_loss = r.text("loop_loss", o.loop_loss);
  o.loop_loss_scale = r.number("loop_loss_scale", o.loop_loss_scale);
  o.optimize_every = r.integer("optimize_every", o.optimize_every);
  o.optimizer_iterations = r.integer("optimizer_iterations", o.optimizer_iterations);
  o.final_iterations = r.integer("final_iterations", o.final_iterations);

  if (o.submap_scans < 1 || o.submap_scans > 100000) r.fail("submap_scans", "must be in [1, 100000]");
  const double res = config.options.resolution;
  checkMapMatcherOptions(r, o, res);
  if (!(o.prior_sigma_xy >= 0.0)) r.fail("prior_sigma_xy", "must be >= 0 (0: no prior)");
  if (!(o.prior_sigma_theta >= 0.0)) r.fail("prior_sigma_theta", "must be >= 0 (0: no prior)");
  if (o.local_search != "off" && o.local_search != "fallback" && o.local_search != "always") {
    r.fail("local_search", "must be off, fallback or always");
  }
  if (!(o.local_search_trigger >= 0.0 && o.local_search_trigger <= 1.0)) r.fail("local_search_trigger", "must be in [0, 1]");
  if (!(o.stationary_tolerance >= 0.0)) r.fail("stationary_tolerance", "must be >= 0");
  if (!(o.local_search_linear_window >= 0.0)) r.fail("local_search_linear_window", "must be >= 0");
  if (!(o.local_search_angular_window >= 0.0 && o.local_search_angular_window <= M_PI)) {
    r.fail("local_search_angular_window", "must be in [0, pi]");
  }
  if (!(o.local_search_linear_step > 0.0)) r.fail("local_search_linear_step", "must be > 0");
  if (!(o.local_search_angular_step > 0.0)) r.fail("local_search_angular_step", "must be > 0");
  if (!(o.local_search_sigma > 0.0)) r.fail("local_search_sigma", "must be > 0");
  if (!(o.local_search_point_spacing >= 0.0)) r.fail("local_search_point_spacing", "must be >= 0");
  if (!(o.loop_max_distance > 0.0)) r.fail("loop_max_distance", "must be > 0");
  if (!(o.loop_linear_window >= 0.0)) r.fail("loop_linear_window", "must be >= 0");
  if (!(o.loop_angular_window >= 0.0 && o.loop_angular_window <= M_PI)) r.fail("loop_angular_window", "must be in [0, pi]");
  if (!(o.loop_angular_step >= 0.0 && o.loop_angular_step <= 0.5)) r.fail("loop_angular_step", "must be in [0, 0.5] rad");
  if (!(o.loop_step_range >= 0.0)) r.fail("loop_step_range", "must be >= 0");
  if (!(o.loop_min_score > 0.0 && o.loop_min_score <= 1.0)) r.fail("loop_min_score", "must be in (0, 1]");
  if (!(o.loop_score_sigma >= 0.25 * res)) r.fail("loop_score_sigma", "must be at least a quarter of a cell");
  if (o.loop_levels < 0 || o.loop_levels > 10) r.fail("loop_levels", "must be in [0, 10]");
  if (!(o.loop_sampling >= 0.0 && o.loop_sampling <= 1.0)) r.fail("loop_sampling", "must be in [0, 1]");
  if (!(o.loop_point_spacing >= 0.0)) r.fail("loop_point_spacing", "must be >= 0");
  if (o.loop_max_points < 1) r.fail("loop_max_points", "must be >= 1");
  if (!(o.loop_min_inlier_fraction >= 0.0 && o.loop_min_inlier_fraction <= 1.0)) {
    r.fail("loop_min_inlier_fraction", "must be in [0, 1]");
  }
  if (!(o.loop_max_refinement > 0.0)) r.fail("loop_max_refinement", "must be > 0");
  if (o.loop_grid_cache < 1) r.fail("loop_grid_cache", "must be >= 1");
  if (o.loop_track_nodes < 0) r.fail("loop_track_nodes", "must be >= 0 (0: off)");
  if (!(o.loop_track_linear_window >= 0.0)) r.fail("loop_track_linear_window", "must be >= 0");
  if (!(o.loop_track_angular_window >= 0.0 && o.loop_track_angular_window <= M_PI)) {
    r.fail("loop_track_angular_window", "must be in [0, pi]");
  }
  for (const char* k : {"sequential_sigma_xy", "sequential_sigma_theta", "submap_sigma_xy", "submap_sigma_theta",
                        "loop_sigma_xy", "loop_sigma_theta"}) {
    if (!(r.number(k, 1.0) > 0.0)) r.fail(k, "must be > 0");
  }
  if (!PoseGraphOptimizer::validLoss(o.loop_loss)) r.fail("loop_loss", "must be squared, huber or cauchy");
  if (!(o.loop_loss_scale > 0.0)) r.fail("loop_loss_scale", "must be > 0");
  if (o.optimize_every < 0) r.fail("optimize_every", "must be >= 0 (0: only before the trajectory is read)");
  if (o.optimizer_iterations < 1 || o.optimizer_iterations > 1000) r.fail("optimizer_iterations", "must be in [1, 1000]");
  if (o.final_iterations < 1 || o.final_iterations > 10000) r.fail("final_iterations", "must be in [1, 10000]");
  return o;
}

void GraphSlam::configureBackend(const SlamConfig& config) {
  g_options_ = readOptions(config);
  const Options& o = g_options_;
  map_options_ = mapOptionsOf(o, options().resolution);

  ScanMatcher::Options s = matcherOptionsOf(o);
  matcher_ = ScanMatcher(s);

  CorrelativeScanMatcher::Options cs;
  cs.linear_window = o.local_search_linear_window;
  cs.angular_window = o.local_search_angular_window;
  cs.linear_step = o.local_search_linear_step;
  cs.angular_step = o.local_search_angular_step;
  cs.sigma = o.local_search_sigma;
  local_search_ = CorrelativeScanMatcher(cs);

  BranchAndBoundMatcher::Options b;
  b.linear_window = o.loop_linear_window;
  b.angular_window = o.loop_angular_window;
  b.angular_step = o.loop_angular_step;
  b.step_range = o.loop_step_range;
  b.min_score = o.loop_min_score;
  loop_matcher_ = BranchAndBoundMatcher(b);
  b.linear_window = o.loop_track_linear_window;
  b.angular_window = o.loop_track_angular_window;
  track_matcher_ = BranchAndBoundMatcher(b);

  PoseGraphOptimizer::Options p;
  p.loss = o.loop_loss;
  p.loss_scale = o.loop_loss_scale;
  p.max_iterations = o.optimizer_iterations;
  p.threads = options().threads;
  optimizer_ = PoseGraphOptimizer(p);

  submaps_.clear();
  active_.clear();
  nodes_.clear();
  graph_ = PoseGraph();
  local_to_global_ = Pose2D();
  dirty_ = false;
  since_optimization_ = 0;
  started_ = false;
  has_motion_ = false;
  last_dt_ = 0.0;
  grid_clock_ = 0;
  stats_ = Stats();
}

Pose2D GraphSlam::predictLocal(const Pose2D& predicted, const Pose2D& odometry) const {
  // The local frame starts as the map frame: the first prediction is the base's.
  if (!started_) return predicted;
  return options().use_odometry ? last_local_ * last_odometry_.between(odometry) : last_local_;
}

bool GraphSlam::standingStill(const Pose2D& odometry) const {
  if (!started_ || !options().use_odometry) return false;
  const Pose2D step = last_odometry_.between(odometry);
  return std::hypot(step.x, step.y) < 1e-6 && std::fabs(step.theta) < 1e-6;
}

Pose2D GraphSlam::matchLocal(const PointCloud& cloud, const Pose2D& predicted, bool standing_still) {
  if (active_.empty()) return predicted;
  const Submap& target = *submaps_[active_.front()].submap;
  if (target.map().empty()) return predicted;
  const Options& o = g_options_;
  ScanMatcher::collectPoints(cloud, o.point_spacing, static_cast<std::size_t>(o.max_points), points_);
  const bool use_prior = o.prior_sigma_xy > 0.0 || o.prior_sigma_theta > 0.0;
  const DistanceField& field = target.map().field();
  // The matcher from `start` (with the prior there, if any).
  auto refine = [&](const Pose2D& start, const Pose2D& from) {
    ScanMatcher::Prior prior;
    if (use_prior) {
      prior.pose = from;
      if (o.prior_sigma_xy > 0.0) prior.information(0, 0) = prior.information(1, 1) = 1.0 / (o.prior_sigma_xy * o.prior_sigma_xy);
      if (o.prior_sigma_theta > 0.0) prior.information(2, 2) = 1.0 / (o.prior_sigma_theta * o.prior_sigma_theta);
    }
    ++stats_.matches;
    return matcher_.match(field, points_, start, use_prior ? &prior : nullptr);
  };
  // A match is plausible when enough points land on the map and it stays near the guess it came from.
  auto plausible = [&](const ScanMatcher::Result& m, const Pose2D& from) {
    const Pose2D& p = m.pose;
    return m.points > 0 && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta) &&
           m.inlier_fraction >= o.min_inlier_fraction &&
           std::hypot(p.x - from.x, p.y - from.y) <= o.max_correction &&
           std::fabs(wheelchair_hw::normalizeAngle(p.theta - from.theta)) <= o.max_rotation_correction;
  };
  ScanMatcher::Result best = refine(predicted, predicted);
  bool best_ok = plausible(best, predicted);
  bool search = o.local_search == "always" ||
                (o.local_search == "fallback" && (!best_ok || best.inlier_fraction < o.local_search_trigger));
  if (search && o.local_search == "fallback" && o.stationary_tolerance > 0.0 && standing_still && best_ok &&
      std::hypot(best.pose.x - predicted.x, best.pose.y - predicted.y) <= o.stationary_tolerance &&
      std::fabs(wheelchair_hw::normalizeAngle(best.pose.theta - predicted.theta)) <= o.stationary_tolerance) {
    search = false;
  }
  if (search) {
    // Hypotheses: the odometry prediction, constant velocity, no motion.
    std::vector<Pose2D> guesses{predicted};
    if (has_motion_) {
      const double dt = cloud.stamp - last_stamp_;
      const double k = last_dt_ > 0.0 ? std::min(3.0, std::max(0.0, dt / last_dt_)) : 1.0;
      guesses.push_back(last_local_ * Pose2D(k * last_motion_.x, k * last_motion_.y, k * last_motion_.theta));
    }
    guesses.push_back(last_local_);
    ScanMatcher::collectPoints(cloud, o.local_search_point_spacing, 0, search_points_);
    for (std::size_t g = 0; g < guesses.size(); ++g) {
      bool repeated = false;  // skip guesses the searches so far covered
      for (std::size_t h = 0; h < g; ++h) {
        repeated = repeated || (std::hypot(guesses[g].x - guesses[h].x, guesses[g].y - guesses[h].y) <=
                                    0.5 * o.local_search_linear_window &&
                                std::fabs(wheelchair_hw::normalizeAngle(guesses[g].theta - guesses[h].theta)) <=
                                    0.5 * o.local_search_angular_window);
      }
      if (repeated) continue;
      const CorrelativeScanMatcher::Result coarse = local_search_.match(field, search_points_, guesses[g]);
      ++stats_.local_searches;
      const ScanMatcher::Result m = refine(coarse.pose, guesses[g]);
      if (plausible(m, guesses[g]) && (!best_ok || m.cost < best.cost)) {
        best = m;
        best_ok = true;
        ++stats_.local_search_wins;
      }
    }
  }
  if (!best_ok) {
    ++stats_.refused;
    return predicted;
  }
  return best.pose;
}

void GraphSlam::advance(const Pose2D& local, const Pose2D& odometry, double stamp) {
  // (Without odometry the base tracks a scan and may then integrate it: one step, not two.)
  if (started_ && stamp > last_stamp_) {
    last_motion_ = last_local_.between(local);
    last_dt_ = stamp - last_stamp_;
    has_motion_ = true;
  }
  if (started_ && stamp == last_stamp_ && has_motion_) {
    last_motion_ = last_motion_ * last_local_.between(local);  // the step's motion, re-matched
  }
  started_ = true;
  last_local_ = local;
  last_odometry_ = odometry;
  last_stamp_ = stamp;
}

void GraphSlam::addSubmap(const Pose2D& local_anchor) {
  SubmapSlot slot;
  slot.submap = std::make_unique<Submap>(map_options_, local_anchor);
  slot.vertex = graph_.addNode(local_to_global_ * local_anchor);
  submaps_.push_back(std::move(slot));
  active_.push_back(submaps_.size() - 1);
}

Pose2D GraphSlam::track(const PointCloud& cloud, const Pose2D& predicted, const Pose2D& odometry) {
  Pose2D local = predictLocal(predicted, odometry);
  if (g_options_.track_scans) local = matchLocal(cloud, local, standingStill(odometry));
  advance(local, odometry, cloud.stamp);
  return local_to_global_ * local;
}

Pose2D GraphSlam::integrate(const PointCloud& cloud, const Pose2D& predicted, const Pose2D& odometry) {
  const Options& o = g_options_;
  const Pose2D local = matchLocal(cloud, predictLocal(predicted, odometry), standingStill(odometry));
  advance(local, odometry, cloud.stamp);

  if (active_.empty()) addSubmap(local);
  for (std::size_t j : active_) submaps_[j].submap->insert(cloud, local);

  // The scan's node and its constraints from local SLAM.
  Node node;
  node.local = local;
  node.vertex = graph_.addNode(local_to_global_ * local, nodes_.empty());
  if (!nodes_.empty()) {
    PoseGraph::Constraint c;
    c.from = nodes_.back().vertex;
    c.to = node.vertex;
    c.relative = nodes_.back().local.between(local);
    c.sigma_xy = o.sequential_sigma_xy;
    c.sigma_theta = o.sequential_sigma_theta;
    c.kind = PoseGraph::Kind::kSequential;
    graph_.addConstraint(c);
  }
  for (std::size_t j : active_) {
    PoseGraph::Constraint c;
    c.from = submaps_[j].vertex;
    c.to = node.vertex;
    c.relative = submaps_[j].submap->anchor().between(local);
    c.sigma_xy = o.submap_sigma_xy;
    c.sigma_theta = o.submap_sigma_theta;
    c.kind = PoseGraph::Kind::kIntraSubmap;
    graph_.addConstraint(c);
  }
  nodes_.push_back(node);
  dirty_ = true;

  // Submap turnover: a new one when the newest is half full, the oldest finished when full.
  if (submaps_[active_.back()].submap->scans() >= o.submap_scans) {
    if (active_.size() >= 2) {
      submaps_[active_.front()].submap->finish();
      active_.erase(active_.begin());
    }
    addSubmap(local);
  }

  if (o.loop_closure) searchLoops(cloud, nodes_.size() - 1);

  ++since_optimization_;
  if (o.optimize_every > 0 && since_optimization_ >= o.optimize_every) optimize(o.optimizer_iterations);
  return local_to_global_ * local;
}

const BranchAndBoundMatcher::Grid& GraphSlam::searchGrid(std::size_t submap) {
  SubmapSlot& slot = submaps_[submap];
  slot.grid_used = ++grid_clock_;
  if (slot.grid) return *slot.grid;
  // Keep at most loop_grid_cache grids: drop the least recently used.
  std::size_t held = 0, oldest = submaps_.size();
  for (std::size_t j = 0; j < submaps_.size(); ++j) {
    if (!submaps_[j].grid) continue;
    ++held;
    if (oldest == submaps_.size() || submaps_[j].grid_used < submaps_[oldest].grid_used) oldest = j;
  }
  if (held >= static_cast<std::size_t>(g_options_.loop_grid_cache) && oldest < submaps_.size()) {
    submaps_[oldest].grid.reset();
  }
  slot.grid = std::make_shared<const BranchAndBoundMatcher::Grid>(slot.submap->map(), g_options_.loop_score_sigma,
                                                                  g_options_.loop_levels);
  ++stats_.grids_built;
  return *slot.grid;
}

void GraphSlam::searchLoops(const PointCloud& cloud, std::size_t node_index) {
  const Options& o = g_options_;
  const auto t0 = std::chrono::steady_clock::now();
  const Node& node = nodes_[node_index];
  const Pose2D global = graph_.pose(node.vertex);
  bool thinned = false;
  for (std::size_t j = 0; j < submaps_.size(); ++j) {
    SubmapSlot& slot = submaps_[j];
    if (!slot.submap->finished()) continue;
    // The scan in the submap's grid frame: from a recent closure and local
    // motion since (tracking), else from the graph's current estimates.
    const bool tracking = o.loop_track_nodes > 0 && slot.closure_node < node_index &&
                          node_index - slot.closure_node <= static_cast<std::size_t>(o.loop_track_nodes);
    Pose2D initial;
    if (tracking) {
      initial = slot.closure_pose * nodes_[slot.closure_node].local.between(node.local);
    } else {
      initial = slot.submap->gridToFrame(graph_.pose(slot.vertex)).inverse() * global;
      if (slot.submap->distanceToScans({initial.x, initial.y}) > o.loop_max_distance) continue;
      slot.sampler += o.loop_sampling;
      if (slot.sampler < 1.0) continue;
      slot.sampler -= 1.0;
    }

    if (!thinned) {
      ScanMatcher::collectPoints(cloud, o.loop_point_spacing, static_cast<std::size_t>(o.loop_max_points), loop_points_);
      ScanMatcher::collectPoints(cloud, o.point_spacing, static_cast<std::size_t>(o.max_points), points_);
      thinned = true;
    }
    if (loop_points_.empty()) return;
    const BranchAndBoundMatcher::Result found =
        (tracking ? track_matcher_ : loop_matcher_).match(searchGrid(j), loop_points_, initial);
    ++stats_.loop_searches;
    stats_.loop_evaluated += found.evaluated;
    if (!found.found) continue;
    ++stats_.loop_candidates;

    // Refine on the submap's distance field with every point.
    const ScanMatcher::Result refined = matcher_.match(slot.submap->map().field(), points_, found.pose);
    const Pose2D& p = refined.pose;
    if (!(refined.points > 0 && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta))) continue;
    if (refined.inlier_fraction < o.loop_min_inlier_fraction) continue;
    if (std::hypot(p.x - found.pose.x, p.y - found.pose.y) > o.loop_max_refinement) continue;
    PoseGraph::Constraint c;
    c.from = slot.vertex;
    c.to = node.vertex;
    c.relative = slot.submap->anchor().between(p);
    c.sigma_xy = o.loop_sigma_xy;
    c.sigma_theta = o.loop_sigma_theta;
    c.robust = true;
    c.kind = PoseGraph::Kind::kLoop;
    graph_.addConstraint(c);
    ++stats_.loop_closures;
    if (tracking) ++stats_.loop_tracked;
    slot.closure_node = node_index;
    slot.closure_pose = p;
    dirty_ = true;
  }
  stats_.loop_s += secondsSince(t0);
}

void GraphSlam::optimize(int iterations) const {
  since_optimization_ = 0;
  if (nodes_.empty()) {
    dirty_ = false;
    return;
  }
  PoseGraphOptimizer::Options po = optimizer_.options();
  po.max_iterations = iterations;
  const PoseGraphOptimizer::Summary s = PoseGraphOptimizer(po).optimize(graph_);
  ++stats_.optimizations;
  stats_.optimization_s += s.seconds;
  dirty_ = false;
  // The local frame follows the oldest active submap (it holds the latest scans).
  const SubmapSlot& front = submaps_[active_.front()];
  local_to_global_ = front.submap->gridToFrame(graph_.pose(front.vertex));
  // Submaps without scans yet were not part of the problem: move them along.
  for (std::size_t j : active_) {
    const SubmapSlot& slot = submaps_[j];
    if (slot.submap->scans() == 0) graph_.setPose(slot.vertex, local_to_global_ * slot.submap->anchor());
  }
}

void GraphSlam::finalize() const {
  if (dirty_) optimize(g_options_.final_iterations);
}

std::vector<Pose2D> GraphSlam::revisedKeyframes() const {
  finalize();
  std::vector<Pose2D> out;
  out.reserve(nodes_.size());
  for (const Node& n : nodes_) out.push_back(graph_.pose(n.vertex));
  return out;
}

OccupancyGrid GraphSlam::map() const {
  finalize();
  // Sum every submap's log-odds into one grid at its optimised pose
  // (nearest-cell resampling from each map cell into the submap).
  const double res = options().resolution, inv = 1.0 / res;
  TileGrid<float> fused(0.0f);
  for (const SubmapSlot& slot : submaps_) {
    const Submap& sm = *slot.submap;
    if (sm.scans() == 0) continue;
    const TileGrid<float>& grid = sm.map().occupancy().grid();
    CellIndex lo, hi;
    if (!grid.cellBounds(lo, hi)) continue;
    const Pose2D to_global = sm.gridToFrame(graph_.pose(slot.vertex));
    const Pose2D to_grid = to_global.inverse();
    double gx0 = 1e300, gy0 = 1e300, gx1 = -1e300, gy1 = -1e300;
    for (int corner = 0; corner < 4; ++corner) {
      const double px = ((corner & 1) ? hi.x + 1 : lo.x) * res, py = ((corner & 2) ? hi.y + 1 : lo.y) * res;
      double wx, wy;
      to_global.transformPoint(px, py, wx, wy);
      gx0 = std::min(gx0, wx);
      gy0 = std::min(gy0, wy);
      gx1 = std::max(gx1, wx);
      gy1 = std::max(gy1, wy);
    }
    const int i0 = static_cast<int>(std::floor(gx0 * inv)), i1 = static_cast<int>(std::floor(gx1 * inv));
    const int j0 = static_cast<int>(std::floor(gy0 * inv)), j1 = static_cast<int>(std::floor(gy1 * inv));
    const double c = std::cos(to_grid.theta), s = std::sin(to_grid.theta);
    for (int j = j0; j <= j1; ++j) {
      const double wy = (j + 0.5) * res;
      for (int i = i0; i <= i1; ++i) {
        const double wx = (i + 0.5) * res;
        const double gx = to_grid.x + c * wx - s * wy, gy = to_grid.y + s * wx + c * wy;
        const float v = grid.get(static_cast<int>(std::floor(gx * inv)), static_cast<int>(std::floor(gy * inv)));
        if (v != 0.0f) fused.at(i, j) += v;
      }
    }
  }
  CellIndex lo, hi;
  if (!fused.cellBounds(lo, hi)) return OccupancyGrid();
  // Crop to the observed cells plus a one-cell margin.
  int x0 = hi.x, y0 = hi.y, x1 = lo.x, y1 = lo.y;
  fused.forEachTile([&](int tx, int ty, const float* cells) {
    constexpr int kTile = TileGrid<float>::kTileSize;
    for (int k = 0; k < TileGrid<float>::kTileCells; ++k) {
      if (cells[k] == 0.0f) continue;
      const int x = tx * kTile + (k & (kTile - 1)), y = ty * kTile + (k >> TileGrid<float>::kTileBits);
      x0 = std::min(x0, x);
      y0 = std::min(y0, y);
      x1 = std::max(x1, x);
      y1 = std::max(y1, y);
    }
  });
  if (x1 < x0) return OccupancyGrid();
  --x0;
  --y0;
  ++x1;
  ++y1;
  OccupancyGrid out(x1 - x0 + 1, y1 - y0 + 1, res, x0 * res, y0 * res, OccupancyGrid::kUnknown);
  const bool probability = g_options_.map_export == "probability";
  const float threshold = static_cast<float>(g_options_.occupied_threshold);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const float v = fused.get(x, y);
      if (v == 0.0f) continue;
      int8_t cell;
      if (probability) {
        cell = static_cast<int8_t>(std::lround(100.0 / (1.0 + std::exp(-static_cast<double>(v)))));
      } else {
        cell = v > threshold ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
      }
      out.set(x - x0, y - y0, cell);
    }
  }
  return out;
}

uint64_t GraphSlam::memoryBytes() const {
  std::size_t bytes = sizeof(*this) + graph_.memoryBytes() + nodes_.capacity() * sizeof(Node) +
                      submaps_.capacity() * sizeof(SubmapSlot) +
                      (points_.capacity() + loop_points_.capacity()) * sizeof(Point2D);
  for (const SubmapSlot& slot : submaps_) {
    bytes += slot.submap->memoryBytes();
    if (slot.grid) bytes += slot.grid->memoryBytes();
  }
  return bytes;
}

}  // namespace slam_plugins
