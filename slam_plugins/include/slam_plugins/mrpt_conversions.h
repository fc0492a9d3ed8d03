#pragma once

#include <mrpt/core/Clock.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/math/TPose3D.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/slam/CICP.h>
#include <mrpt/system/COutputLogger.h>

#include <string>

#include "slam_plugins/mrpt_icp_options.h"
#include "slam_plugins/point_cloud.h"
#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_hw/pose2d.h"

namespace slam_plugins {

// What the MRPT backends (slam_mrpt) share: the project's clouds, poses and
// stamps as MRPT observations, actions and poses, and MRPT's grids back as
// OccupancyGrid. Only slam_mrpt and its tests include this header (it pulls
// in MRPT); the backends' own headers stay MRPT-free.
class MrptConversions {
 public:
  static mrpt::poses::CPose2D toMrpt(const wheelchair_hw::Pose2D& p) { return {p.x, p.y, p.theta}; }
  static wheelchair_hw::Pose2D fromMrpt(const mrpt::poses::CPose2D& p) { return {p.x(), p.y(), p.phi()}; }
  static wheelchair_hw::Pose2D fromMrpt(const mrpt::poses::CPose3D& p) { return {p.x(), p.y(), p.yaw()}; }
  static wheelchair_hw::Pose2D fromMrpt(const mrpt::math::TPose3D& p) { return {p.x, p.y, p.yaw}; }
  // Seconds (the project's stamps) as an MRPT time point and back.
  static mrpt::Clock::time_point toTime(double stamp) { return mrpt::Clock::fromDouble(stamp); }

  // One group of a cloud as a 2D range scan taken from the group's origin:
  // MRPT's scans are evenly spaced beams, so the returns are binned again at
  // the original beam spacing (recovered from the points' bearings; beams
  // dropped as NaN or too close stay invalid). Beams without a return
  // (PointCloud misses) become invalid ranges at max_range, which MRPT's grid
  // clears as free space; they give no ICP points. Null when the group is empty.
  static mrpt::obs::CObservation2DRangeScan::Ptr toRangeScan(const PointCloud::Group& group, double max_range,
                                                             double range_std, double stamp,
                                                             const std::string& label);
  // Every group of `cloud`, labelled "lidar0", "lidar1", ... in group order.
  static mrpt::obs::CSensoryFrame toSensoryFrame(const PointCloud& cloud, double max_range, double range_std);

  // An odometry increment (in the frame of the previous pose) as the action
  // MRPT's map builders take, with MRPT's closed-form Gaussian motion model.
  static mrpt::obs::CActionCollection toOdometryAction(
      const wheelchair_hw::Pose2D& increment, double stamp,
      const mrpt::obs::CActionRobotMovement2D::TMotionModelOptions& model =
          mrpt::obs::CActionRobotMovement2D::TMotionModelOptions());

  // MRPT's cells hold the probability of being free (log-odds, 0 = never
  // observed). kProbability: occupancy 0..100 = round(100 * (1 - p_free)),
  // -1 never observed; kTrinary: 100 where more likely occupied, 0 where more
  // likely free, -1 never observed or undecided.
  enum class Export { kProbability, kTrinary };
  // The grid's cells keep their places; (shift_x, shift_y) is added to its origin.
  static wheelchair_hw::OccupancyGrid toOccupancyGrid(const mrpt::maps::COccupancyGridMap2D& grid,
                                                      Export mode = Export::kProbability, double shift_x = 0.0,
                                                      double shift_y = 0.0);

  static mrpt::slam::CICP::TConfigParams toIcpParams(const MrptIcpOptions& o);

  // MRPT's loggers print to the console from INFO up: quiet keeps errors only.
  static mrpt::system::VerbosityLevel verbosity(bool verbose) {
    return verbose ? mrpt::system::LVL_INFO : mrpt::system::LVL_ERROR;
  }
};

}  // namespace slam_plugins
