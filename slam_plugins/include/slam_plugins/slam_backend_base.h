#pragma once

#include <vector>

#include "slam_plugins/point_cloud.h"
#include "slam_plugins/slam_backend.h"

namespace slam_plugins {

// The bookkeeping every backend shares, so that a backend only matches and
// maps: scan validation, the motion gate (integrate after linear_update or
// angular_update of odometry), merging the latest scan of every LiDAR into
// one cloud in base_link (native multi-LiDAR), odometry prediction, the online
// and revised trajectories at every scan stamp, and timing.
class SlamBackendBase : public SlamBackend {
 public:
  void configure(const SlamConfig& config) final;
  bool addScan(const wheelchair_hw::Scan& scan, const wheelchair_hw::Pose2D& odometry) final;
  wheelchair_hw::Pose2D pose() const final { return pose_; }
  wheelchair_hw::Pose2D mapToOdom() const final { return pose_ * odometry_.inverse(); }
  std::vector<wheelchair_hw::StampedPose> trajectory() const final;
  CostSummary cost() const final;

  const SlamOptions& options() const { return options_; }

 protected:
  // Reads the backend's own keys (config.backendReader()); rejects unknown ones.
  virtual void configureBackend(const SlamConfig& config) = 0;
  // The motion gate opened (or first scan): match `cloud` against the map
  // starting from `predicted` (the map pose odometry predicts), insert it, and
  // return the estimated map pose of base_link.
  virtual wheelchair_hw::Pose2D integrate(const PointCloud& cloud, const wheelchair_hw::Pose2D& predicted,
                                          const wheelchair_hw::Pose2D& odometry) = 0;
  // Between integrations: by default the odometry prediction; a backend may
  // scan-match here without changing the map.
  virtual wheelchair_hw::Pose2D track(const PointCloud& cloud, const wheelchair_hw::Pose2D& predicted,
                                      const wheelchair_hw::Pose2D& odometry);
  // The map poses of all integrated scans as now believed (index = order of
  // integration); by default the poses integrate() returned. Full-SLAM
  // backends override this.
  virtual std::vector<wheelchair_hw::Pose2D> revisedKeyframes() const { return keyframes_; }
  virtual uint64_t memoryBytes() const { return 0; }

  const std::vector<wheelchair_hw::Pose2D>& onlineKeyframes() const { return keyframes_; }

 private:
  // cos and sin of each beam's angle, recomputed when the scan's angles change.
  struct BeamDirections {
    double angle_min = 0.0, angle_increment = 0.0;
    std::vector<double> cos, sin;
    void update(const wheelchair_hw::Scan& scan);
  };
  struct SensorScan {
    std::string name;
    wheelchair_hw::Scan scan;
    wheelchair_hw::Pose2D odometry;  // at its stamp
    BeamDirections directions;
  };
  struct Entry {
    double stamp;
    std::size_t keyframe;          // the integration this scan's pose hangs off
    wheelchair_hw::Pose2D offset;  // keyframe pose^-1 * online pose
  };

  PointCloud buildCloud(const wheelchair_hw::Pose2D& odometry, double stamp);

  SlamOptions options_;
  bool configured_ = false;
  std::vector<SensorScan> latest_;  // one per sensor name
  std::vector<wheelchair_hw::Pose2D> keyframes_;
  std::vector<Entry> entries_;
  wheelchair_hw::Pose2D pose_;
  wheelchair_hw::Pose2D odometry_;
  wheelchair_hw::Pose2D integrated_odometry_;  // at the last integration
  double last_stamp_ = -1e300;
  CostSummary cost_;
};

}  // namespace slam_plugins
