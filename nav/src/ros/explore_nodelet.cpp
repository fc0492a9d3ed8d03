// The Explore nodelet: frontier exploration as explore_lite does it, a client
// of the move_base action (wheelchair_nav/MoveBase, or any move_base).
//
// Subscribes  map (nav_msgs/OccupancyGrid: the SLAM map), tf (global_frame -> base_frame)
// Action      move_base (client): the goals
// Publishes   ~status (std_msgs/String, latched): "exploring: ...", then
//             "exploration done: <why>" when no frontier is left or at the time limit
// Parameters  ~global_frame (map), ~base_frame (base_link), ~frequency (10 Hz: how often
//             the explorer looks; it reselects every 3 s), ~time_limit (0 s: none),
//             ~potential_scale (0.15 per m: explore_lite's 3 per cell at 0.05 m), ~gain_scale (1), ~min_frontier_size (0.5 m),
//             ~progress_timeout (30 s: a goal not approached in this long is blacklisted),
//             ~switch_margin (0: the best frontier always wins), ~blacklist_retries (2: when every
//             frontier left is blacklisted, clear the blacklist and try again, this many times),
//             ~reachable_goals (only goals the chair's centre can reach through the costmap),
//             ~goal_path_distance (a frontier's distance is that way to its goal); both false;
//             ~view_gain_scale (0: explore_lite's choice; > 0: next best view, a frontier's cost
//             less this per m2 of unknown space the LiDARs would see from its goal, the goal
//             kept while its frontier is there), ~view_range (6 m), ~scan_topics ([scan]: with
//             the view gain, each topic's first scan and tf give a LiDAR's mount and field of
//             view; exploring starts once every topic has one)
#include <actionlib/client/simple_action_client.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "wheelchair_hw/ros_conversions.h"
#include "wheelchair_nav/costmap.h"
#include "wheelchair_nav/explorer.h"
#include "wheelchair_nav/map_padding.h"
#include "scan_observation.h"
#include "tf_pose.h"

namespace wheelchair_nav {

using wheelchair_hw::Pose2D;

class ExploreNodelet : public nodelet::Nodelet {
 private:
  using Client = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;

  void onInit() override;
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onScan(std::size_t topic, const sensor_msgs::LaserScan::ConstPtr& msg);
  // With the view gain: true once every scan topic has given its LiDAR (and the explorer has them).
  bool haveSensors();
  void onTimer(const ros::TimerEvent&);
  bool lookupPose(Pose2D& pose);
  Navigator::State goalState();
  void publishStatus(const std::string& text);

  std::mutex mutex_;
  Explorer::Options options_;
  std::unique_ptr<Explorer> explorer_;
  std::vector<std::string> scan_topics_;
  std::vector<ros::Subscriber> scan_subs_;
  std::vector<sensor_msgs::LaserScan::ConstPtr> first_scans_;  // per topic
  bool sensors_set_ = true;  // false while the view gain waits for the LiDARs
  std::unique_ptr<Costmap> costmap_;
  wheelchair_hw::OccupancyGrid map_;
  bool has_map_ = false;
  bool goal_sent_ = false;
  std::string global_frame_ = "map", base_frame_ = "base_link";
  std::string last_status_;

  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<Client> client_;
  ros::Publisher status_pub_;
  ros::Subscriber map_sub_;
  ros::Timer timer_;
};

void ExploreNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  status_pub_ = pnh.advertise<std_msgs::String>("status", 1, true);
  Explorer::Options o;
  o.time_limit_s = pnh.param("time_limit", 0.0);
  o.frontiers.potential_scale = pnh.param("potential_scale", o.frontiers.potential_scale);
  o.frontiers.gain_scale = pnh.param("gain_scale", o.frontiers.gain_scale);
  o.frontiers.min_frontier_size = pnh.param("min_frontier_size", o.frontiers.min_frontier_size);
  o.progress_timeout_s = pnh.param("progress_timeout", o.progress_timeout_s);
  o.switch_margin = pnh.param("switch_margin", o.switch_margin);
  o.blacklist_retries = pnh.param("blacklist_retries", o.blacklist_retries);
  o.reachable_goals = pnh.param("reachable_goals", o.reachable_goals);
  o.goal_path_distance = pnh.param("goal_path_distance", o.goal_path_distance);
  o.view_gain_scale = pnh.param("view_gain_scale", o.view_gain_scale);
  o.view.max_range_m = pnh.param("view_range", o.view.max_range_m);
  scan_topics_ = pnh.param("scan_topics", std::vector<std::string>{"scan"});
  const double rate = pnh.param("frequency", 10.0);
  global_frame_ = pnh.param<std::string>("global_frame", global_frame_);
  base_frame_ = pnh.param<std::string>("base_frame", base_frame_);
  try {
    if (!(rate > 0.0 && rate <= 100.0)) throw std::invalid_argument("~frequency must be in (0, 100] Hz");
    if (!(o.time_limit_s >= 0.0)) throw std::invalid_argument("~time_limit must be >= 0 s");
    if (o.view_gain_scale > 0.0 && scan_topics_.empty()) {
      throw std::invalid_argument("~scan_topics is empty: the view gain needs the LiDARs' scans");
    }
    explorer_ = std::make_unique<Explorer>(o);
  } catch (const std::exception& e) {
    NODELET_ERROR("Explore: %s; not exploring", e.what());
    publishStatus(std::string("not exploring: ") + e.what());
    return;
  }
  options_ = o;
  if (o.view_gain_scale > 0.0) {
    sensors_set_ = false;
    first_scans_.resize(scan_topics_.size());
    for (std::size_t k = 0; k < scan_topics_.size(); ++k) {
      scan_subs_.push_back(nh.subscribe<sensor_msgs::LaserScan>(
          scan_topics_[k], 1, [this, k](const sensor_msgs::LaserScan::ConstPtr& msg) { onScan(k, msg); }));
    }
  }
  map_sub_ = nh.subscribe("map", 1, &ExploreNodelet::onMap, this);
  timer_ = nh.createTimer(ros::Duration(1.0 / rate), &ExploreNodelet::onTimer, this);
  publishStatus("exploring: waiting for the map and move_base");
  NODELET_INFO("Explore: goals through %s", nh.resolveName("move_base").c_str());
}

void ExploreNodelet::publishStatus(const std::string& text) {
  if (text == last_status_) return;
  last_status_ = text;
  std_msgs::String s;
  s.data = text;
  status_pub_.publish(s);
}

void ExploreNodelet::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  wheelchair_hw::OccupancyGrid grid;
  try {
    grid = wheelchair_hw::fromOccupancyGridMsg(*msg);
  } catch (const std::exception& e) {
    NODELET_WARN_THROTTLE(5.0, "Explore: map dropped: %s", e.what());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);  // the timer grows it to hold the chair
  try {
    makeOrUpdateCostmap(costmap_, grid);
    map_ = std::move(grid);
    has_map_ = true;
  } catch (const std::exception& e) {
    NODELET_WARN_THROTTLE(5.0, "Explore: map dropped: %s", e.what());
  }
}

void ExploreNodelet::onScan(std::size_t topic, const sensor_msgs::LaserScan::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!first_scans_[topic]) first_scans_[topic] = msg;
}

bool ExploreNodelet::haveSensors() {
  if (sensors_set_) return true;
  std::vector<wheelchair_hw::SensorMount> sensors;
  for (std::size_t k = 0; k < scan_topics_.size(); ++k) {
    const sensor_msgs::LaserScan::ConstPtr& msg = first_scans_[k];
    if (!msg) {
      publishStatus("exploring: waiting for a scan on " + getNodeHandle().resolveName(scan_topics_[k]) +
                    " (its LiDAR, for the view gain)");
      return false;
    }
    try {
      // A fixed mount: the latest transform.
      const geometry_msgs::TransformStamped t = tf_->lookupTransform(base_frame_, msg->header.frame_id, ros::Time(0));
      const wheelchair_hw::SensorMount mount = wheelchair_hw::mountFromTransformMsg(t.transform, msg->header.frame_id);
      sensors.push_back(ViewGain::sensorOf(wheelchair_hw::fromLaserScan(*msg, mount)));
    } catch (const std::exception& e) {
      first_scans_[k].reset();  // try the next one
      publishStatus("exploring: no mount for the scans of " + getNodeHandle().resolveName(scan_topics_[k]) + " (" +
                    e.what() + ")");
      return false;
    }
  }
  Explorer::Options o = options_;
  o.view.sensors = sensors;
  explorer_ = std::make_unique<Explorer>(o);
  sensors_set_ = true;
  scan_subs_.clear();
  for (const wheelchair_hw::SensorMount& m : sensors) {
    NODELET_INFO("Explore: view gain from '%s' at (%.3f, %.3f, yaw %.3f), field of view %.0f deg, %.1f m",
                 m.name.c_str(), m.x, m.y, m.yaw, m.fov * 180.0 / M_PI, m.max_range);
  }
  return true;
}

bool ExploreNodelet::lookupPose(Pose2D& pose) {
  double stamp = 0.0;
  return lookupPose2D(*tf_, global_frame_, base_frame_, pose, stamp);
}

// The state of the goal last sent, as the Explorer reads a navigator's.
Navigator::State ExploreNodelet::goalState() {
  if (!goal_sent_) return Navigator::State::kIdle;
  using State = actionlib::SimpleClientGoalState;
  const State s = client_->getState();
  if (s == State::SUCCEEDED) return Navigator::State::kSucceeded;
  if (s == State::PENDING || s == State::ACTIVE) return Navigator::State::kFollowing;
  return Navigator::State::kAborted;  // aborted, rejected, preempted, recalled, lost
}

void ExploreNodelet::onTimer(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Made here, not in onInit: the action client's constructor waits for a
  // valid time, and on /clock the simulator that publishes it may load after
  // this nodelet; tf is listened to from then on too.
  if (!client_) {
    client_ = std::make_unique<Client>(getNodeHandle(), "move_base", false);  // our threads spin it
    tf_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, getNodeHandle());
  }
  if (explorer_->done() || !has_map_) return;
  if (!client_->isServerConnected()) {
    publishStatus("exploring: waiting for move_base");
    return;
  }
  if (!haveSensors()) return;
  Pose2D pose;
  if (!lookupPose(pose)) {
    publishStatus("exploring: no pose (" + global_frame_ + " -> " + base_frame_ + " is not on tf)");
    return;
  }
  // The chair off the map's edge (the map came before tf, and a chair standing
  // still gets no new map): grow it, as MoveBase does.
  if (!holdsWithMargin(map_, pose.x, pose.y, 2.0)) {
    map_ = padToInclude(map_, pose.x, pose.y, 2.0);
    costmap_->setMap(map_);
  }
  costmap_->clearFootprint(pose);  // the chair stands there (as MoveBase's costmap has it)
  const Explorer::Decision d = explorer_->update(map_, *costmap_, pose, ros::Time::now().toSec(), goalState());
  if (d.kind == Explorer::Decision::Kind::kDone) {
    if (goal_sent_ && goalState() == Navigator::State::kFollowing) client_->cancelGoal();
    publishStatus("exploration done: " + d.reason);
    NODELET_INFO("Explore: exploration done: %s", d.reason.c_str());
    return;
  }
  if (d.kind == Explorer::Decision::Kind::kNewGoal) {
    move_base_msgs::MoveBaseGoal goal;
    goal.target_pose.header.frame_id = global_frame_;
    goal.target_pose.header.stamp = ros::Time::now();
    goal.target_pose.pose = wheelchair_hw::toPoseMsg(d.goal);
    client_->sendGoal(goal);
    goal_sent_ = true;
    char text[128];
    std::snprintf(text, sizeof text, "exploring: goal (%.2f, %.2f), %zu frontiers", d.goal.x, d.goal.y, d.frontiers);
    publishStatus(text);
  }
}

}  // namespace wheelchair_nav

PLUGINLIB_EXPORT_CLASS(wheelchair_nav::ExploreNodelet, nodelet::Nodelet)
