#include "slam_plugins/mrpt_conversions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace slam_plugins {

using mrpt::obs::CObservation2DRangeScan;
using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;

namespace {
constexpr double kTwoPi = 2.0 * M_PI;
// Bearings closer than this (rad) are one beam.
constexpr double kSameBearing = 1e-7;
// A group never becomes more beams than this (a guard against a degenerate spacing).
constexpr std::size_t kMaxBeams = 100000;

struct Beam {
  double bearing;  // in the sensor frame, (-pi, pi]
  double range;
  bool hit;
};
}  // namespace

CObservation2DRangeScan::Ptr MrptConversions::toRangeScan(const PointCloud::Group& group, double max_range,
                                                          double range_std, double stamp, const std::string& label) {
  const Pose2D& o = group.origin;
  std::vector<Beam> beams;
  beams.reserve(group.hits.size() + group.misses.size());
  auto add = [&](const Point2D& p, bool hit) {
    const double dx = p.x - o.x, dy = p.y - o.y;
    const double r = std::hypot(dx, dy);
    if (!(r > 0.0) || !std::isfinite(r)) return;
    beams.push_back({wheelchair_hw::normalizeAngle(std::atan2(dy, dx) - o.theta), r, hit});
  };
  for (const Point2D& p : group.hits) add(p, true);
  for (const Point2D& p : group.misses) add(p, false);
  if (beams.empty()) return nullptr;
  std::sort(beams.begin(), beams.end(), [](const Beam& a, const Beam& b) { return a.bearing < b.bearing; });

  // The beam spacing: the smallest step between distinct bearings (the points
  // are exact, so every step is a multiple of it).
  const std::size_t n = beams.size();
  double step = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < n; ++i) {
    const double d = beams[i].bearing - beams[i - 1].bearing;
    if (d > kSameBearing) step = std::min(step, d);
  }
  // Start after the widest gap round the circle, so that a full-circle scan
  // is not cut inside its data.
  std::size_t start = 0;
  double widest = beams[0].bearing + kTwoPi - beams[n - 1].bearing;
  for (std::size_t i = 1; i < n; ++i) {
    const double gap = beams[i].bearing - beams[i - 1].bearing;
    if (gap > widest) {
      widest = gap;
      start = i;
    }
  }
  const double first = beams[start].bearing;
  auto offset = [&](double bearing) {
    double a = bearing - first;
    if (a < 0.0) a += kTwoPi;
    return a;
  };
  double span = 0.0;
  for (const Beam& b : beams) span = std::max(span, offset(b.bearing));
  std::size_t count = 1;
  if (std::isfinite(step) && span > kSameBearing) {
    count = static_cast<std::size_t>(std::llround(span / step)) + 1;
    if (count > kMaxBeams) {
      count = kMaxBeams;
      step = span / static_cast<double>(count - 1);
    }
  } else {
    step = 0.0;
  }

  auto scan = std::make_shared<CObservation2DRangeScan>();
  scan->resizeScan(count);
  for (std::size_t i = 0; i < count; ++i) {
    scan->setScanRange(i, static_cast<float>(max_range));
    scan->setScanRangeValidity(i, false);
  }
  for (const Beam& b : beams) {
    if (!b.hit) continue;  // stays an invalid range: no echo
    const std::size_t i =
        count == 1 ? 0 : std::min(count - 1, static_cast<std::size_t>(std::llround(offset(b.bearing) / step)));
    if (!scan->getScanRangeValidity(i) || b.range < scan->getScanRange(i)) {
      scan->setScanRange(i, static_cast<float>(b.range));
      scan->setScanRangeValidity(i, true);
    }
  }
  // MRPT's beam i points at -aperture/2 + i * aperture/(count - 1) from the
  // sensor's yaw (right to left).
  const double aperture = step * static_cast<double>(count - 1);
  scan->aperture = static_cast<float>(aperture);
  scan->rightToLeft = true;
  scan->maxRange = static_cast<float>(max_range);
  scan->stdError = static_cast<float>(range_std);
  scan->sensorPose = mrpt::poses::CPose3D(o.x, o.y, 0.0, wheelchair_hw::normalizeAngle(o.theta + first + 0.5 * aperture),
                                          0.0, 0.0);
  scan->sensorLabel = label;
  scan->timestamp = toTime(stamp);
  return scan;
}

mrpt::obs::CSensoryFrame MrptConversions::toSensoryFrame(const PointCloud& cloud, double max_range,
                                                         double range_std) {
  mrpt::obs::CSensoryFrame sf;
  for (std::size_t i = 0; i < cloud.groups.size(); ++i) {
    auto scan = toRangeScan(cloud.groups[i], max_range, range_std, cloud.stamp, "lidar" + std::to_string(i));
    if (scan) sf.insert(scan);
  }
  return sf;
}

mrpt::obs::CActionCollection MrptConversions::toOdometryAction(
    const Pose2D& increment, double stamp, const mrpt::obs::CActionRobotMovement2D::TMotionModelOptions& model) {
  mrpt::obs::CActionRobotMovement2D motion;
  motion.computeFromOdometry(toMrpt(increment), model);
  motion.timestamp = toTime(stamp);
  mrpt::obs::CActionCollection actions;
  actions.insert(motion);
  return actions;
}

OccupancyGrid MrptConversions::toOccupancyGrid(const mrpt::maps::COccupancyGridMap2D& grid, Export mode,
                                               double shift_x, double shift_y) {
  const int w = static_cast<int>(grid.getSizeX()), h = static_cast<int>(grid.getSizeY());
  OccupancyGrid out(w, h, grid.getResolution(), grid.getXMin() + shift_x, grid.getYMin() + shift_y,
                    OccupancyGrid::kUnknown);
  const auto& raw = grid.getRawMap();
  for (int cy = 0; cy < h; ++cy) {
    for (int cx = 0; cx < w; ++cx) {
      const auto l = raw[static_cast<std::size_t>(cx) + static_cast<std::size_t>(cy) * static_cast<std::size_t>(w)];
      if (l == 0) continue;  // never observed (or back to even odds)
      if (mode == Export::kTrinary) {
        out.set(cx, cy, l < 0 ? OccupancyGrid::kOccupied : OccupancyGrid::kFree);
      } else {
        const double free = mrpt::maps::COccupancyGridMap2D::l2p(l);
        const long occupancy = std::lround(100.0 * (1.0 - free));
        out.set(cx, cy, static_cast<int8_t>(std::clamp(occupancy, 0L, 100L)));
      }
    }
  }
  return out;
}

mrpt::slam::CICP::TConfigParams MrptConversions::toIcpParams(const MrptIcpOptions& o) {
  mrpt::slam::CICP::TConfigParams p;
  p.ICP_algorithm = o.algorithm == "levenberg_marquardt" ? mrpt::slam::icpLevenbergMarquardt : mrpt::slam::icpClassic;
  p.maxIterations = static_cast<unsigned int>(o.max_iterations);
  p.thresholdDist = o.threshold_dist;
  p.thresholdAng = o.threshold_ang;
  p.ALFA = o.alfa;
  p.smallestThresholdDist = o.smallest_threshold_dist;
  p.onlyUniqueRobust = o.only_unique_robust;
  p.corresponding_points_decimation = static_cast<uint32_t>(o.decimation);
  return p;
}

}  // namespace slam_plugins
