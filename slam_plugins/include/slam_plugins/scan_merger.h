#pragma once

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/scan.h"

namespace slam_plugins {

// Merges the latest scans of N LiDARs into one virtual scan seen from the
// origin of an output frame (base_link), as ira_laser_tools'
// laserscan_multi_merger does, without ever waiting for an input: each merge
// uses the latest scan of every input that is not older than max_age.
//
// Geometry: each return of an input scan is placed in the output frame at the
// scan's own stamp through the scan's mount (scan.mount.pose(): the sensor in
// the output frame), then moved to the merge stamp with odometry when both
// odometry poses are known (motion compensation: the output frame moved
// between the two stamps), and binned by its bearing from the output origin.
// Bin i is centred on angle_min + i * angle_increment; each bin keeps the
// nearest range in [range_min, range_max]. Bins without a return are +inf
// (REP-117: no return), or, with unseen_bins = kNaN, NaN when no beam of any
// fresh input pointed into them at all (REP-117: no measurement), so that a
// SLAM does not clear free space through the blind spots between sensors.
//
// Beams within one input scan are taken as simultaneous (the simulator's
// are; a spinning LiDAR's time_increment is not compensated).
class ScanMerger {
 public:
  enum class UnseenBins { kInfinity, kNaN };

  struct Options {
    std::string name = "merged";  // mount name of the merged scan
    double angle_min = -M_PI;     // rad, in the output frame
    double angle_max = M_PI;      // rad; a span of 2 pi (or more) is a full circle
    double angle_increment = M_PI / 360.0;  // rad (0.5 deg)
    double range_min = 0.0;  // m, from the output origin
    double range_max = 30.0; // m
    double max_age = 0.5;    // s; an input's latest scan older than this is left out
    UnseenBins unseen_bins = UnseenBins::kInfinity;
  };

  // What one merge used.
  struct Summary {
    std::size_t inputs_used = 0;
    std::size_t stale_inputs = 0;    // had a scan, older than max_age
    std::size_t missing_inputs = 0;  // never had a scan
    std::size_t compensated_inputs = 0;  // moved to the merge stamp with odometry
    std::size_t returns = 0;         // returns that landed in a bin
  };

  // Throws std::invalid_argument naming the option on a bad value.
  ScanMerger(const Options& options, std::size_t inputs);

  const Options& options() const { return options_; }
  std::size_t inputs() const { return latest_.size(); }
  std::size_t beams() const { return beams_; }
  bool fullCircle() const { return full_circle_; }
  double binAngle(std::size_t i) const { return options_.angle_min + static_cast<double>(i) * options_.angle_increment; }
  // The bin a bearing (rad, any value) falls in; false outside the field of view.
  bool binOf(double bearing, std::size_t& bin) const;

  // The latest scan of `input` (0 .. inputs()-1, std::out_of_range beyond):
  // scan.mount.pose() is the sensor in the output frame; `odometry` the
  // output frame's odometry pose at scan.stamp, when known.
  void setScan(std::size_t input, const wheelchair_hw::Scan& scan,
               const std::optional<wheelchair_hw::Pose2D>& odometry = std::nullopt);
  bool hasScan(std::size_t input) const { return latest_.at(input).valid; }
  // The newest stamp of any input; -inf when none has a scan.
  double newestStamp() const;

  // The merged scan at `stamp` (mount at the output origin, named
  // options.name), with `odometry` the output frame's odometry pose at stamp
  // when known. Inputs newer than `stamp` are used too (moved back in time).
  wheelchair_hw::Scan merge(double stamp, const std::optional<wheelchair_hw::Pose2D>& odometry = std::nullopt,
                            Summary* summary = nullptr) const;
  // merge() at newestStamp() with the odometry of the input that has it (an
  // empty scan at -inf when no input has a scan yet).
  wheelchair_hw::Scan mergeLatest(Summary* summary = nullptr) const;

 private:
  struct Input {
    bool valid = false;
    wheelchair_hw::Scan scan;
    std::optional<wheelchair_hw::Pose2D> odometry;
  };

  Options options_;
  std::size_t beams_ = 0;
  bool full_circle_ = false;
  std::vector<Input> latest_;
};

}  // namespace slam_plugins
