#include "slam_plugins/scan_merger.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace slam_plugins {

using wheelchair_hw::Pose2D;
using wheelchair_hw::Scan;

namespace {
constexpr double kTwoPi = 2.0 * M_PI;
constexpr std::size_t kMaxBeams = 1u << 20;

[[noreturn]] void bad(const std::string& option, const std::string& what) {
  throw std::invalid_argument("ScanMerger: " + option + " " + what);
}
}  // namespace

ScanMerger::ScanMerger(const Options& options, std::size_t inputs) : options_(options), latest_(inputs) {
  const Options& o = options_;
  if (inputs == 0) bad("inputs", "must be at least one");
  if (!std::isfinite(o.angle_min) || !std::isfinite(o.angle_max)) bad("angle_min/angle_max", "must be finite");
  if (!(o.angle_increment > 0.0) || !std::isfinite(o.angle_increment)) bad("angle_increment", "must be > 0");
  if (!(o.angle_max > o.angle_min)) bad("angle_max", "must be above angle_min");
  if (!(o.range_min >= 0.0) || !std::isfinite(o.range_min)) bad("range_min", "must be >= 0");
  if (!(o.range_max > o.range_min) || !std::isfinite(o.range_max)) bad("range_max", "must be finite and above range_min");
  if (!(o.max_age > 0.0)) bad("max_age", "must be > 0 s");
  const double span = o.angle_max - o.angle_min;
  full_circle_ = span >= kTwoPi - 1e-6;
  const double n = full_circle_ ? std::round(kTwoPi / o.angle_increment) : std::floor(span / o.angle_increment + 1e-6) + 1.0;
  if (!(n >= 1.0) || n > static_cast<double>(kMaxBeams)) {
    bad("angle_increment", "gives " + std::to_string(n) + " bins (1 to " + std::to_string(kMaxBeams) + " allowed)");
  }
  beams_ = static_cast<std::size_t>(n);
}

bool ScanMerger::binOf(double bearing, std::size_t& bin) const {
  const double inc = options_.angle_increment;
  // Offset from angle_min wrapped to [-inc/2, 2 pi - inc/2), so that a bearing
  // just below angle_min still rounds into bin 0.
  double d = std::fmod(bearing - options_.angle_min + 0.5 * inc, kTwoPi);
  if (d < 0.0) d += kTwoPi;
  d -= 0.5 * inc;
  long i = std::lround(d / inc);
  if (full_circle_) {
    i %= static_cast<long>(beams_);
    if (i < 0) i += static_cast<long>(beams_);
  } else if (i < 0 || i >= static_cast<long>(beams_)) {
    return false;
  }
  bin = static_cast<std::size_t>(i);
  return true;
}

void ScanMerger::setScan(std::size_t input, const Scan& scan, const std::optional<Pose2D>& odometry) {
  Input& in = latest_.at(input);
  in.valid = true;
  in.scan = scan;
  in.odometry = odometry;
}

double ScanMerger::newestStamp() const {
  double t = -std::numeric_limits<double>::infinity();
  for (const Input& in : latest_) {
    if (in.valid) t = std::max(t, in.scan.stamp);
  }
  return t;
}

Scan ScanMerger::mergeLatest(Summary* summary) const {
  const Input* newest = nullptr;
  for (const Input& in : latest_) {
    if (in.valid && (!newest || in.scan.stamp > newest->scan.stamp)) newest = &in;
  }
  if (!newest) return merge(-std::numeric_limits<double>::infinity(), std::nullopt, summary);
  return merge(newest->scan.stamp, newest->odometry, summary);
}

Scan ScanMerger::merge(double stamp, const std::optional<Pose2D>& odometry, Summary* summary) const {
  const Options& o = options_;
  Summary s;
  Scan out;
  out.stamp = stamp;
  out.angle_min = o.angle_min;
  out.angle_increment = o.angle_increment;
  out.mount.name = o.name;
  out.mount.x = out.mount.y = out.mount.z = out.mount.yaw = 0.0;
  out.mount.fov = full_circle_ ? kTwoPi : static_cast<double>(beams_ - 1) * o.angle_increment;
  out.mount.min_range = o.range_min;
  out.mount.max_range = o.range_max;
  out.mount.beams = static_cast<int>(beams_);
  out.mount.noise_std = 0.0;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const float unseen = o.unseen_bins == UnseenBins::kNaN ? std::numeric_limits<float>::quiet_NaN() : kInf;
  out.ranges.assign(beams_, unseen);
  std::vector<double> nearest(beams_, std::numeric_limits<double>::infinity());
  std::vector<char> seen(beams_, 0);  // a beam (with or without a return) pointed into the bin

  const std::optional<Pose2D> now_inverse = odometry ? std::optional<Pose2D>(odometry->inverse()) : std::nullopt;
  for (const Input& in : latest_) {
    if (!in.valid) {
      ++s.missing_inputs;
      continue;
    }
    const Scan& scan = in.scan;
    if (stamp - scan.stamp > o.max_age) {
      ++s.stale_inputs;
      continue;
    }
    ++s.inputs_used;
    // The sensor in the output frame at `stamp`.
    Pose2D sensor = scan.mount.pose();
    if (now_inverse && in.odometry) {
      sensor = *now_inverse * *in.odometry * sensor;
      ++s.compensated_inputs;
    }
    const double c = std::cos(sensor.theta), sn = std::sin(sensor.theta);
    const double lo = std::max(0.0, scan.mount.min_range);
    const double hi = scan.mount.max_range > lo ? scan.mount.max_range : std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
      const double r = scan.ranges[i];
      if (std::isnan(r) || r < lo) continue;  // invalid, -inf (too close) or below the sensor's minimum
      const bool no_return = r >= hi;  // +inf or at the sensor's limit
      const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
      // A beam without a return still says where the sensor looked: along it, at its limit.
      const double range = no_return ? (std::isfinite(hi) ? hi : o.range_max) : r;
      const double px = range * std::cos(a), py = range * std::sin(a);
      const double x = sensor.x + c * px - sn * py, y = sensor.y + sn * px + c * py;
      std::size_t bin;
      if (!binOf(std::atan2(y, x), bin)) continue;
      if (no_return) {
        seen[bin] = 1;
        continue;
      }
      const double d = std::hypot(x, y);
      if (d < o.range_min) continue;  // e.g. the chair itself: says nothing about the bin
      seen[bin] = 1;
      if (d > o.range_max) continue;
      if (d < nearest[bin]) nearest[bin] = d;
      ++s.returns;
    }
  }
  for (std::size_t b = 0; b < beams_; ++b) {
    if (std::isfinite(nearest[b])) {
      out.ranges[b] = static_cast<float>(nearest[b]);
    } else if (seen[b]) {
      out.ranges[b] = kInf;
    }
  }
  if (summary) *summary = s;
  return out;
}

}  // namespace slam_plugins
