#include "slam_plugins/mrpt_icp_slam.h"

#include <mrpt/maps/CMultiMetricMap.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/slam/CMetricMapBuilderICP.h>

#include "slam_plugins/mrpt_conversions.h"

namespace slam_plugins {

using wheelchair_hw::ConfigReader;
using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;

struct MrptIcpSlam::Impl {
  mrpt::slam::CMetricMapBuilderICP builder;
  Pose2D last_odometry;  // at the last integration
  double last_stamp = -1e300;
  bool started = false;
  uint64_t processed = 0;
};

MrptIcpSlam::MrptIcpSlam() : impl_(std::make_unique<Impl>()) {}
MrptIcpSlam::~MrptIcpSlam() = default;

MrptIcpSlam::Options MrptIcpSlam::readOptions(const SlamConfig& config) {
  const ConfigReader r = config.backendReader();
  r.allowOnly({"icp_algorithm", "icp_max_iterations", "icp_threshold_dist", "icp_threshold_ang", "icp_alfa",
               "icp_smallest_threshold_dist", "icp_only_unique_robust", "icp_decimation", "min_goodness",
               "match_against_grid", "point_spacing", "occupancy_certainty", "range_std", "map_export", "verbose"});
  Options o;
  o.icp = MrptIcpOptions::read(r, o.icp);
  o.min_goodness = r.number("min_goodness", o.min_goodness);
  o.match_against_grid = r.boolean("match_against_grid", o.match_against_grid);
  o.point_spacing = r.number("point_spacing", o.point_spacing);
  o.occupancy_certainty = r.number("occupancy_certainty", o.occupancy_certainty);
  o.range_std = r.number("range_std", o.range_std);
  o.map_export = r.text("map_export", o.map_export);
  o.verbose = r.boolean("verbose", o.verbose);
  if (!(o.min_goodness >= 0.0 && o.min_goodness < 1.0)) r.fail("min_goodness", "must be in [0, 1)");
  if (!(o.point_spacing >= 0.0)) r.fail("point_spacing", "must be >= 0");
  if (!(o.occupancy_certainty > 0.5 && o.occupancy_certainty < 1.0)) r.fail("occupancy_certainty", "must be in (0.5, 1)");
  if (!(o.range_std > 0.0)) r.fail("range_std", "must be > 0");
  if (o.map_export != "probability" && o.map_export != "trinary") r.fail("map_export", "must be probability or trinary");
  if (!config.options.use_odometry) {
    throw wheelchair_hw::ConfigError(config.source, "use_odometry",
                                     "mrpt_icp needs odometry (MRPT's map builder is driven by odometry actions)");
  }
  return o;
}

void MrptIcpSlam::configureBackend(const SlamConfig& config) {
  icp_options_ = readOptions(config);
  const Options& o = icp_options_;
  impl_ = std::make_unique<Impl>();
  mrpt::slam::CMetricMapBuilderICP& b = impl_->builder;
  b.setVerbosityLevel(MrptConversions::verbosity(o.verbose));

  // Process every integration: the base's motion gate already chose them.
  b.ICP_options.insertionLinDistance = 0.0;
  b.ICP_options.insertionAngDistance = 0.0;
  b.ICP_options.localizationLinDistance = 0.0;
  b.ICP_options.localizationAngDistance = 0.0;
  b.ICP_options.minICPgoodnessToAccept = o.min_goodness;
  b.ICP_options.matchAgainstTheGrid = o.match_against_grid;

  const double res = options().resolution;
  const double max_range = options().max_range;
  mrpt::maps::CSimplePointsMap::TMapDefinition points;
  points.insertionOpts.minDistBetweenLaserPoints = static_cast<float>(o.point_spacing);
  points.insertionOpts.isPlanarMap = true;
  points.insertionOpts.also_interpolate = false;
  mrpt::maps::COccupancyGridMap2D::TMapDefinition grid;
  grid.resolution = static_cast<float>(res);
  grid.min_x = grid.min_y = -10.0f;  // grows as needed
  grid.max_x = grid.max_y = 10.0f;
  grid.insertionOpts.maxDistanceInsertion = static_cast<float>(max_range);
  grid.insertionOpts.maxOccupancyUpdateCertainty = static_cast<float>(o.occupancy_certainty);
  grid.insertionOpts.considerInvalidRangesAsFreeSpace = true;
  b.ICP_options.mapInitializers.clear();
  b.ICP_options.mapInitializers.push_back(points);
  b.ICP_options.mapInitializers.push_back(grid);

  b.ICP_params = MrptConversions::toIcpParams(o.icp);
  b.initialize();  // empty map; MRPT's frame is the SLAM map frame (see integrate)
}

Pose2D MrptIcpSlam::integrate(const PointCloud& cloud, const Pose2D& predicted, const Pose2D& odometry) {
  Impl& s = *impl_;
  // MRPT's pose starts at the origin of the map frame and follows the summed
  // increments: the first increment is the predicted pose itself.
  const Pose2D increment = s.started ? s.last_odometry.between(odometry) : predicted;
  // MRPT wants strictly increasing odometry stamps (two LiDARs may share one).
  const double stamp = std::max(cloud.stamp, s.last_stamp + 1e-6);
  mrpt::obs::CActionCollection action = MrptConversions::toOdometryAction(increment, stamp);
  mrpt::obs::CSensoryFrame frame = MrptConversions::toSensoryFrame(cloud, options().max_range, icp_options_.range_std);
  for (auto& obs : frame) obs->timestamp = MrptConversions::toTime(stamp);
  s.builder.processActionObservation(action, frame);
  ++s.processed;
  s.started = true;
  s.last_odometry = odometry;
  s.last_stamp = stamp;
  return MrptConversions::fromMrpt(s.builder.getCurrentPoseEstimation()->getMeanVal());
}

OccupancyGrid MrptIcpSlam::map() const {
  const mrpt::maps::CMultiMetricMap* maps = impl_->builder.getCurrentlyBuiltMetricMap();
  const auto grid = maps ? maps->mapByClass<mrpt::maps::COccupancyGridMap2D>() : nullptr;
  if (!grid) return OccupancyGrid();
  return MrptConversions::toOccupancyGrid(*grid, icp_options_.map_export == "trinary"
                                                     ? MrptConversions::Export::kTrinary
                                                     : MrptConversions::Export::kProbability);
}

MrptIcpSlam::Stats MrptIcpSlam::stats() const {
  Stats st;
  st.processed = impl_->processed;
  st.inserted = impl_->builder.getCurrentlyBuiltMapSize();
  return st;
}

uint64_t MrptIcpSlam::memoryBytes() const {
  const mrpt::maps::CMultiMetricMap* maps = impl_->builder.getCurrentlyBuiltMetricMap();
  if (!maps) return 0;
  uint64_t bytes = 0;
  if (const auto grid = maps->mapByClass<mrpt::maps::COccupancyGridMap2D>()) {
    bytes += static_cast<uint64_t>(grid->getRawMap().capacity()) * sizeof(mrpt::maps::COccupancyGridMap2D::cellType);
  }
  if (const auto points = maps->mapByClass<mrpt::maps::CSimplePointsMap>()) {
    bytes += static_cast<uint64_t>(points->size()) * 3 * sizeof(float);
  }
  return bytes;
}

}  // namespace slam_plugins
