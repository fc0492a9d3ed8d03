// The Costmap nodelet: the SLAM map inflated for the chair's footprint, with
// the live scans marked and cleared, for the GlobalPlanner and Controller
// nodelets (and rviz). MoveBase keeps its own costmap; this is the same core
// as a part of its own.
//
// Subscribes  map (nav_msgs/OccupancyGrid), ~scan_topics (sensor_msgs/LaserScan)
// Publishes   costmap (nav_msgs/OccupancyGrid, latched, at ~publish_frequency:
//             0..98 inflated cost, 99 inscribed, 100 lethal, -1 unknown;
//             Costmap::mapFromCostGrid turns it back into the same costmap)
// Parameters  ~global_frame (map), ~base_frame (base_link), ~publish_frequency
//             (5 Hz), ~scan_topics ([laser/scan])
// The map is grown round the chair, as MoveBase does, so that a forward
// LiDAR's map still has the chair on it, and the cells under the chair's
// footprint count as free (it stands there).
#include <nav_msgs/OccupancyGrid.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "wheelchair_hw/ros_conversions.h"
#include "wheelchair_nav/costmap.h"
#include "wheelchair_nav/map_padding.h"
#include "scan_observation.h"
#include "tf_pose.h"

namespace wheelchair_nav {

using wheelchair_hw::Pose2D;

class CostmapNodelet : public nodelet::Nodelet {
 public:
  ~CostmapNodelet() override { timer_.stop(); }

 private:
  void onInit() override;
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg);
  void onTimer(const ros::TimerEvent&);

  std::mutex mutex_;
  std::unique_ptr<Costmap> costmap_;
  wheelchair_hw::OccupancyGrid map_;
  std::map<std::string, Costmap::Observation> observations_;  // per scan frame, newest
  std::string global_frame_ = "map", base_frame_ = "base_link";
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher costmap_pub_;
  std::vector<ros::Subscriber> subs_;
  ros::Timer timer_;
};

void CostmapNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  global_frame_ = pnh.param<std::string>("global_frame", global_frame_);
  base_frame_ = pnh.param<std::string>("base_frame", base_frame_);
  double rate = pnh.param("publish_frequency", 5.0);
  if (!(rate > 0.0 && rate <= 50.0)) {
    NODELET_ERROR("Costmap: ~publish_frequency must be in (0, 50] Hz; using 5");
    rate = 5.0;
  }
  std::vector<std::string> scan_topics{"laser/scan"};
  pnh.param("scan_topics", scan_topics, scan_topics);
  tf_ = std::make_unique<tf2_ros::Buffer>();
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh);
  costmap_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("costmap", 1, true);
  subs_.push_back(nh.subscribe("map", 1, &CostmapNodelet::onMap, this));
  for (const std::string& t : scan_topics) subs_.push_back(nh.subscribe(t, 5, &CostmapNodelet::onScan, this));
  timer_ = nh.createTimer(ros::Duration(1.0 / rate), &CostmapNodelet::onTimer, this);
  NODELET_INFO("Costmap: %g Hz, %zu scan topic(s)", rate, scan_topics.size());
}

void CostmapNodelet::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  wheelchair_hw::OccupancyGrid grid;
  try {
    grid = wheelchair_hw::fromOccupancyGridMsg(*msg);
  } catch (const std::exception& e) {
    NODELET_WARN_THROTTLE(5.0, "Costmap: map dropped: %s", e.what());
    return;
  }
  Pose2D pose;
  double stamp = 0.0;
  if (lookupPose2D(*tf_, global_frame_, base_frame_, pose, stamp)) grid = padToInclude(grid, pose.x, pose.y, 2.0);
  std::lock_guard<std::mutex> lock(mutex_);
  map_ = grid;
  try {
    makeOrUpdateCostmap(costmap_, map_);
  } catch (const std::exception& e) {
    NODELET_WARN_THROTTLE(5.0, "Costmap: map dropped: %s", e.what());
  }
}

void CostmapNodelet::onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
  Costmap::Observation o;
  if (!observationFromScanMsg(*tf_, global_frame_, *msg, o)) return;  // not localised yet
  std::lock_guard<std::mutex> lock(mutex_);
  observations_[msg->header.frame_id] = std::move(o);
}

void CostmapNodelet::onTimer(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!costmap_) return;
  Pose2D pose;
  double stamp = 0.0;
  const bool have_pose = lookupPose2D(*tf_, global_frame_, base_frame_, pose, stamp);
  if (have_pose && !holdsWithMargin(map_, pose.x, pose.y, 2.0)) {
    map_ = padToInclude(map_, pose.x, pose.y, 2.0);
    costmap_->setMap(map_);
  }
  std::vector<Costmap::Observation> obs;
  for (const auto& kv : observations_) obs.push_back(kv.second);
  costmap_->replaceObservations(obs);
  if (have_pose) costmap_->clearFootprint(pose);  // the chair stands there
  costmap_pub_.publish(wheelchair_hw::toOccupancyGridMsg(costmap_->toOccupancyGrid(), ros::Time::now(), global_frame_));
}

}  // namespace wheelchair_nav

PLUGINLIB_EXPORT_CLASS(wheelchair_nav::CostmapNodelet, nodelet::Nodelet)
