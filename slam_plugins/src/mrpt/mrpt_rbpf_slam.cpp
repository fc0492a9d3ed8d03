#include "slam_plugins/mrpt_rbpf_slam.h"

#include <mrpt/maps/CMultiMetricMap.h>
#include <mrpt/maps/CMultiMetricMapPDF.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimpleMap.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/random/RandomGenerators.h>
#include <mrpt/slam/CMetricMapBuilderRBPF.h>

#include <algorithm>
#include <cmath>
#include <deque>

#include "slam_plugins/mrpt_conversions.h"

namespace slam_plugins {

using wheelchair_hw::ConfigReader;
using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;

struct MrptRbpfSlam::Impl {
  std::unique_ptr<mrpt::slam::CMetricMapBuilderRBPF> builder;
  mrpt::obs::CActionRobotMovement2D::TMotionModelOptions motion;
  Pose2D last_odometry;  // at the last integration
  // MRPT works in a frame shifted to the first pose (its grids start at
  // +-10 m round their origin and grow to whatever they must cover: odometry
  // far from its origin would make every particle's grid that large).
  Pose2D anchor;
  Pose2D toMap(const Pose2D& local) const { return anchor * local; }
  double last_stamp = -1e300;
  bool started = false;
  uint64_t steps = 0;
  uint64_t map_updates = 0;

  // The particle with the largest weight (MRPT keeps log-weights).
  std::size_t best() const {
    const auto& parts = builder->mapPDF.m_particles;
    std::size_t b = 0;
    for (std::size_t i = 1; i < parts.size(); ++i) {
      if (parts[i].log_w > parts[b].log_w) b = i;
    }
    return b;
  }
};

MrptRbpfSlam::MrptRbpfSlam() : impl_(std::make_unique<Impl>()) {}
MrptRbpfSlam::~MrptRbpfSlam() = default;

MrptRbpfSlam::Options MrptRbpfSlam::readOptions(const SlamConfig& config) {
  const ConfigReader r = config.backendReader();
  r.allowOnly({"proposal", "resampling", "resampling_threshold", "optimal_max_samples", "pow_factor",
               "max_loglikelihood_range", "icp_min_quality", "icp_map", "point_spacing", "icp_algorithm",
               "icp_max_iterations", "icp_threshold_dist", "icp_threshold_ang", "icp_alfa", "icp_smallest_threshold_dist",
               "icp_only_unique_robust", "icp_decimation", "motion_a1", "motion_a2", "motion_a3", "motion_a4",
               "motion_min_std_xy", "motion_min_std_phi", "lf_sigma", "lf_decimation", "lf_max_distance", "lf_z_hit",
               "lf_z_random", "lf_cache", "occupancy_certainty", "range_std", "map_export", "map_insertion_distance",
               "map_insertion_angle", "verbose"});
  Options o;
  o.proposal = r.text("proposal", o.proposal);
  o.resampling = r.text("resampling", o.resampling);
  o.resampling_threshold = r.number("resampling_threshold", o.resampling_threshold);
  o.optimal_max_samples = r.integer("optimal_max_samples", o.optimal_max_samples);
  o.pow_factor = r.number("pow_factor", o.pow_factor);
  o.max_loglikelihood_range = r.number("max_loglikelihood_range", o.max_loglikelihood_range);
  o.icp_min_quality = r.number("icp_min_quality", o.icp_min_quality);
  o.icp_map = r.text("icp_map", o.icp_map);
  o.point_spacing = r.number("point_spacing", o.point_spacing);
  o.icp = MrptIcpOptions::read(r, o.icp);
  o.motion_a1 = r.number("motion_a1", o.motion_a1);
  o.motion_a2 = r.number("motion_a2", o.motion_a2);
  o.motion_a3 = r.number("motion_a3", o.motion_a3);
  o.motion_a4 = r.number("motion_a4", o.motion_a4);
  o.motion_min_std_xy = r.number("motion_min_std_xy", o.motion_min_std_xy);
  o.motion_min_std_phi = r.number("motion_min_std_phi", o.motion_min_std_phi);
  o.lf_sigma = r.number("lf_sigma", o.lf_sigma);
  o.lf_decimation = r.integer("lf_decimation", o.lf_decimation);
  o.lf_max_distance = r.number("lf_max_distance", o.lf_max_distance);
  o.lf_z_hit = r.number("lf_z_hit", o.lf_z_hit);
  o.lf_z_random = r.number("lf_z_random", o.lf_z_random);
  o.lf_cache = r.boolean("lf_cache", o.lf_cache);
  o.occupancy_certainty = r.number("occupancy_certainty", o.occupancy_certainty);
  o.range_std = r.number("range_std", o.range_std);
  o.map_export = r.text("map_export", o.map_export);
  o.map_insertion_distance = r.number("map_insertion_distance", o.map_insertion_distance);
  o.map_insertion_angle = r.number("map_insertion_angle", o.map_insertion_angle);
  o.verbose = r.boolean("verbose", o.verbose);

  if (o.proposal != "icp" && o.proposal != "optimal" && o.proposal != "standard") {
    r.fail("proposal", "must be icp, optimal or standard");
  }
  if (o.resampling != "multinomial" && o.resampling != "residual" && o.resampling != "stratified" &&
      o.resampling != "systematic") {
    r.fail("resampling", "must be multinomial, residual, stratified or systematic");
  }
  if (!(o.resampling_threshold >= 0.0 && o.resampling_threshold <= 1.0)) r.fail("resampling_threshold", "must be in [0, 1]");
  if (o.optimal_max_samples < 1 || o.optimal_max_samples > 100000) r.fail("optimal_max_samples", "must be in [1, 100000]");
  if (!(o.pow_factor > 0.0 && o.pow_factor <= 1.0)) r.fail("pow_factor", "must be in (0, 1]");
  if (!(o.max_loglikelihood_range > 0.0)) r.fail("max_loglikelihood_range", "must be > 0");
  if (!(o.icp_min_quality >= 0.0 && o.icp_min_quality <= 1.0)) r.fail("icp_min_quality", "must be in [0, 1]");
  if (o.icp_map != "grid" && o.icp_map != "points") r.fail("icp_map", "must be grid or points");
  if (!(o.point_spacing >= 0.0 && o.point_spacing <= 1.0)) r.fail("point_spacing", "must be in [0, 1] m");
  if (o.icp_map == "grid" && o.icp.algorithm == "levenberg_marquardt") {
    r.fail("icp_algorithm", "levenberg_marquardt needs icp_map: points (MRPT's LM ICP aligns two point maps)");
  }
  if (!(o.motion_a1 >= 0.0)) r.fail("motion_a1", "must be >= 0");
  if (!(o.motion_a2 >= 0.0)) r.fail("motion_a2", "must be >= 0");
  if (!(o.motion_a3 >= 0.0)) r.fail("motion_a3", "must be >= 0");
  if (!(o.motion_a4 >= 0.0)) r.fail("motion_a4", "must be >= 0");
  if (!(o.motion_min_std_xy > 0.0)) r.fail("motion_min_std_xy", "must be > 0");
  if (!(o.motion_min_std_phi > 0.0)) r.fail("motion_min_std_phi", "must be > 0");
  if (!(o.lf_sigma > 0.0)) r.fail("lf_sigma", "must be > 0");
  if (o.lf_decimation < 1 || o.lf_decimation > 1000) r.fail("lf_decimation", "must be in [1, 1000]");
  if (!(o.lf_max_distance > 0.0)) r.fail("lf_max_distance", "must be > 0");
  if (!(o.lf_z_hit >= 0.0 && o.lf_z_hit <= 1.0)) r.fail("lf_z_hit", "must be in [0, 1]");
  if (!(o.lf_z_random >= 0.0 && o.lf_z_random <= 1.0)) r.fail("lf_z_random", "must be in [0, 1]");
  if (!(o.occupancy_certainty > 0.5 && o.occupancy_certainty < 1.0)) r.fail("occupancy_certainty", "must be in (0.5, 1)");
  if (!(o.range_std > 0.0)) r.fail("range_std", "must be > 0");
  if (o.map_export != "probability" && o.map_export != "trinary") r.fail("map_export", "must be probability or trinary");
  if (!(o.map_insertion_distance >= 0.0)) r.fail("map_insertion_distance", "must be >= 0");
  if (!(o.map_insertion_angle >= 0.0)) r.fail("map_insertion_angle", "must be >= 0");
  if ((o.map_insertion_distance > 0.0) != (o.map_insertion_angle > 0.0)) {
    r.fail(o.map_insertion_distance > 0.0 ? "map_insertion_angle" : "map_insertion_distance",
           "map_insertion_distance and map_insertion_angle are both 0 (every integration) or both > 0");
  }
  if (!config.options.use_odometry) {
    throw wheelchair_hw::ConfigError(config.source, "use_odometry",
                                     "mrpt_rbpf needs odometry (MRPT's map builder is driven by odometry actions)");
  }
  return o;
}

void MrptRbpfSlam::configureBackend(const SlamConfig& config) {
  rbpf_options_ = readOptions(config);
  const Options& o = rbpf_options_;
  using mrpt::bayes::CParticleFilter;

  mrpt::slam::CMetricMapBuilderRBPF::TConstructionOptions c;
  c.verbosity_level = MrptConversions::verbosity(o.verbose);
  // Every integration is a filter step (it always follows some motion) and, unless spaced, a map update.
  const bool spaced = o.map_insertion_distance > 0.0;
  c.insertionLinDistance = static_cast<float>(o.map_insertion_distance);
  c.insertionAngDistance = o.map_insertion_angle;
  c.localizeLinDistance = 0.0f;
  c.localizeAngDistance = 0.0f;

  CParticleFilter::TParticleFilterOptions& pf = c.PF_options;
  pf.PF_algorithm = o.proposal == "icp"       ? CParticleFilter::pfOptimalProposal
                    : o.proposal == "optimal" ? CParticleFilter::pfAuxiliaryPFOptimal
                                              : CParticleFilter::pfStandardProposal;
  pf.resamplingMethod = o.resampling == "multinomial" ? CParticleFilter::prMultinomial
                        : o.resampling == "residual"  ? CParticleFilter::prResidual
                        : o.resampling == "stratified" ? CParticleFilter::prStratified
                                                       : CParticleFilter::prSystematic;
  pf.adaptiveSampleSize = false;
  pf.sampleSize = static_cast<unsigned int>(options().particles);
  pf.BETA = o.resampling_threshold;
  pf.powFactor = o.pow_factor;
  pf.max_loglikelihood_dyn_range = o.max_loglikelihood_range;
  pf.pfAuxFilterOptimal_MaximumSearchSamples = static_cast<unsigned int>(o.optimal_max_samples);

  // ICP against the grid (0) or the points map (3).
  c.predictionOptions.pfOptimalProposal_mapSelection = o.icp_map == "points" ? 3 : 0;
  c.predictionOptions.ICPGlobalAlign_MinQuality = static_cast<float>(o.icp_min_quality);
  c.predictionOptions.icp_params = MrptConversions::toIcpParams(o.icp);

  mrpt::maps::COccupancyGridMap2D::TMapDefinition grid;
  grid.resolution = static_cast<float>(options().resolution);
  grid.min_x = grid.min_y = -10.0f;  // grows as needed
  grid.max_x = grid.max_y = 10.0f;
  grid.insertionOpts.maxDistanceInsertion = static_cast<float>(options().max_range);
  grid.insertionOpts.maxOccupancyUpdateCertainty = static_cast<float>(o.occupancy_certainty);
  grid.insertionOpts.considerInvalidRangesAsFreeSpace = true;
  grid.likelihoodOpts.likelihoodMethod = mrpt::maps::COccupancyGridMap2D::lmLikelihoodField_Thrun;
  grid.likelihoodOpts.LF_stdHit = static_cast<float>(o.lf_sigma);
  grid.likelihoodOpts.LF_decimation = static_cast<uint32_t>(o.lf_decimation);
  grid.likelihoodOpts.LF_maxCorrsDistance = static_cast<float>(o.lf_max_distance);
  grid.likelihoodOpts.LF_zHit = static_cast<float>(o.lf_z_hit);
  grid.likelihoodOpts.LF_zRandom = static_cast<float>(o.lf_z_random);
  grid.likelihoodOpts.LF_maxRange = static_cast<float>(options().max_range);
  grid.likelihoodOpts.enableLikelihoodCache = o.lf_cache;
  c.mapsInitializers.push_back(grid);
  if (o.proposal == "icp" && o.icp_map == "points") {
    mrpt::maps::CSimplePointsMap::TMapDefinition points;
    points.insertionOpts.minDistBetweenLaserPoints = static_cast<float>(o.point_spacing);
    points.insertionOpts.isPlanarMap = true;
    points.genericMapParams.enableObservationLikelihood = false;  // weights from the grid alone
    c.mapsInitializers.push_back(points);
  }

  impl_ = std::make_unique<Impl>();
  impl_->builder = std::make_unique<mrpt::slam::CMetricMapBuilderRBPF>(c);
  impl_->builder->options.debugForceInsertion = !spaced;
  impl_->builder->setVerbosityLevel(c.verbosity_level);
  impl_->builder->mapPDF.setVerbosityLevel(c.verbosity_level);

  auto& g = impl_->motion.gaussianModel;
  impl_->motion.modelSelection = mrpt::obs::CActionRobotMovement2D::mmGaussian;
  g.a1 = o.motion_a1;
  g.a2 = o.motion_a2;
  g.a3 = o.motion_a3;
  g.a4 = o.motion_a4;
  g.minStdXY = o.motion_min_std_xy;
  g.minStdPHI = o.motion_min_std_phi;

  mrpt::random::getRandomGenerator().randomize(static_cast<uint32_t>(options().seed));
}

Pose2D MrptRbpfSlam::integrate(const PointCloud& cloud, const Pose2D& predicted, const Pose2D& odometry) {
  Impl& s = *impl_;
  // MRPT wants increasing stamps (two LiDARs may share one).
  const double stamp = std::max(cloud.stamp, s.last_stamp + 1e-6);
  mrpt::obs::CSensoryFrame frame = MrptConversions::toSensoryFrame(cloud, options().max_range, rbpf_options_.range_std);
  for (auto& obs : frame) obs->timestamp = MrptConversions::toTime(stamp);
  if (!s.started) {
    // Every particle starts at the predicted pose; the first cloud only
    // builds the maps (a filter step against empty maps would just scatter
    // the particles).
    s.anchor = Pose2D(predicted.x, predicted.y, 0.0);
    const mrpt::poses::CPosePDFGaussian start(MrptConversions::toMrpt(s.anchor.inverse() * predicted));
    s.builder->initialize(mrpt::maps::CSimpleMap(), &start);
    s.builder->mapPDF.insertObservation(frame);
    ++s.map_updates;
  } else {
    mrpt::obs::CActionCollection action =
        MrptConversions::toOdometryAction(s.last_odometry.between(odometry), stamp, s.motion);
    s.builder->processActionObservation(action, frame);
    if (s.builder->m_statsLastIteration.observationsInserted) ++s.map_updates;
  }
  ++s.steps;
  s.started = true;
  s.last_odometry = odometry;
  s.last_stamp = stamp;
  return s.toMap(MrptConversions::fromMrpt(s.builder->getCurrentPoseEstimation()->getMeanVal()));
}

std::vector<Pose2D> MrptRbpfSlam::revisedKeyframes() const {
  std::vector<Pose2D> out = onlineKeyframes();
  if (!impl_->builder || !impl_->started) return out;
  std::deque<mrpt::math::TPose3D> path;
  impl_->builder->mapPDF.getPath(impl_->best(), path);
  // The path has one pose per filter step after the start; its tail matches
  // the integrations.
  const std::size_t n = std::min(out.size(), path.size());
  for (std::size_t i = 0; i < n; ++i) {
    out[out.size() - n + i] = impl_->toMap(MrptConversions::fromMrpt(path[path.size() - n + i]));
  }
  return out;
}

OccupancyGrid MrptRbpfSlam::map() const {
  if (!impl_->builder || !impl_->started) return OccupancyGrid();
  const auto& best = impl_->builder->mapPDF.m_particles[impl_->best()];
  const auto grid = best.d->mapTillNow.mapByClass<mrpt::maps::COccupancyGridMap2D>();
  if (!grid) return OccupancyGrid();
  return MrptConversions::toOccupancyGrid(*grid,
                                          rbpf_options_.map_export == "trinary" ? MrptConversions::Export::kTrinary
                                                                                : MrptConversions::Export::kProbability,
                                          impl_->anchor.x, impl_->anchor.y);
}

MrptRbpfSlam::Stats MrptRbpfSlam::stats() const {
  Stats st;
  st.steps = impl_->steps;
  st.map_updates = impl_->map_updates;
  return st;
}

std::vector<std::pair<Pose2D, double>> MrptRbpfSlam::particles() const {
  std::vector<std::pair<Pose2D, double>> out;
  if (!impl_->builder) return out;
  const auto& parts = impl_->builder->mapPDF.m_particles;
  if (parts.empty()) return out;
  const double top = parts[impl_->best()].log_w;
  double sum = 0.0;
  for (const auto& p : parts) {
    const Pose2D local = p.d->robotPath.empty() ? Pose2D() : MrptConversions::fromMrpt(p.d->robotPath.back());
    const Pose2D pose = impl_->toMap(local);
    const double w = std::exp(p.log_w - top);
    out.emplace_back(pose, w);
    sum += w;
  }
  for (auto& p : out) p.second /= sum;
  return out;
}

uint64_t MrptRbpfSlam::memoryBytes() const {
  if (!impl_->builder) return 0;
  uint64_t bytes = 0;
  for (const auto& p : impl_->builder->mapPDF.m_particles) {
    if (const auto grid = p.d->mapTillNow.mapByClass<mrpt::maps::COccupancyGridMap2D>()) {
      bytes += static_cast<uint64_t>(grid->getRawMap().capacity()) * sizeof(mrpt::maps::COccupancyGridMap2D::cellType);
    }
    bytes += static_cast<uint64_t>(p.d->robotPath.size()) * sizeof(mrpt::math::TPose3D);
  }
  return bytes;
}

}  // namespace slam_plugins
