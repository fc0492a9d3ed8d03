#include "slam_plugins/correlative_scan_matcher.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace slam_plugins {

using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;

CorrelativeScanMatcher::CorrelativeScanMatcher(const Options& options) : options_(options) {
  if (!(options_.linear_step > 0.0) || !(options_.angular_step > 0.0)) {
    throw std::invalid_argument("CorrelativeScanMatcher: steps must be > 0");
  }
  if (!(options_.sigma > 0.0)) throw std::invalid_argument("CorrelativeScanMatcher: sigma must be > 0");
  if (!(options_.linear_window >= 0.0) || !(options_.angular_window >= 0.0)) {
    throw std::invalid_argument("CorrelativeScanMatcher: windows must be >= 0");
  }
}

CorrelativeScanMatcher::Result CorrelativeScanMatcher::match(const DistanceField& field,
                                                             const std::vector<Point2D>& points,
                                                             const Pose2D& initial) const {
  Result best;
  best.pose = initial;
  if (points.empty()) return best;
  // Point score by distance, tabulated over [0, max_distance].
  constexpr int kTable = 256;
  const double max_d = field.maxDistance();
  double table[kTable + 1];
  const double inv_two_sigma2 = 1.0 / (2.0 * options_.sigma * options_.sigma);
  for (int k = 0; k <= kTable; ++k) {
    const double d = max_d * k / kTable;
    table[k] = std::exp(-d * d * inv_two_sigma2);
  }
  const double to_index = kTable / max_d;
  const double inv_res = 1.0 / field.resolution();
  const int na = static_cast<int>(std::floor(options_.angular_window / options_.angular_step + 1e-9));
  const int nl = static_cast<int>(std::floor(options_.linear_window / options_.linear_step + 1e-9));
  std::vector<double> rx(points.size()), ry(points.size());
  const double n = static_cast<double>(points.size());
  double best_key = -1.0;
  for (int a = -na; a <= na; ++a) {
    const double theta = initial.theta + a * options_.angular_step;
    const double c = std::cos(theta), s = std::sin(theta);
    for (std::size_t i = 0; i < points.size(); ++i) {
      rx[i] = initial.x + c * points[i].x - s * points[i].y;
      ry[i] = initial.y + s * points[i].x + c * points[i].y;
    }
    for (int iy = -nl; iy <= nl; ++iy) {
      const double ty = iy * options_.linear_step;
      for (int ix = -nl; ix <= nl; ++ix) {
        const double tx = ix * options_.linear_step;
        double sum = 0.0;
        for (std::size_t i = 0; i < points.size(); ++i) {
          const CellIndex cell{static_cast<int>(std::floor((rx[i] + tx) * inv_res)),
                               static_cast<int>(std::floor((ry[i] + ty) * inv_res))};
          const int k = static_cast<int>(field.distance(cell) * to_index + 0.5);
          sum += table[k < kTable ? k : kTable];
        }
        ++best.evaluated;
        // A tiny pull towards the initial guess breaks ties (flat scores in featureless spots).
        const double key = sum / n - 1e-9 * (std::abs(ix) + std::abs(iy) + std::abs(a));
        if (key > best_key) {
          best_key = key;
          best.score = sum / n;
          best.pose = Pose2D(initial.x + tx, initial.y + ty, wheelchair_hw::normalizeAngle(theta));
        }
      }
    }
  }
  return best;
}

}  // namespace slam_plugins
