// The MoveBase nodelet: the Navigator on the SLAM map, the live scans and tf,
// as move_base offers it (the Explore nodelet sends it exploration goals).
//
// Subscribes  map (nav_msgs/OccupancyGrid), ~scan_topics (sensor_msgs/LaserScan),
//             odom (nav_msgs/Odometry: the velocity), move_base_simple/goal
//             (geometry_msgs/PoseStamped, in the map frame)
// Action      move_base (move_base_msgs/MoveBase): succeeded, or aborted with the reason
// Publishes   cmd_vel (geometry_msgs/Twist) at ~controller_frequency, ~plan (nav_msgs/Path),
//             ~nav_status (std_msgs/String, latched: the navigator's state and reason),
//             ~costmap (nav_msgs/OccupancyGrid, 1 Hz: 0..98 inflated cost, 99 inscribed,
//             100 lethal, -1 unknown; for rviz)
// Parameters  ~planner ompl | grid (default ompl), ~global_frame (map), ~base_frame
//             (base_link), ~controller_frequency (10 Hz), ~scan_topics ([laser/scan]),
//             ~allow_unknown (false: plan through known free space only; true for
//             exploration, whose goals lie at the edge of the map), ~stale_pose (0.5 s),
//             ~keep_current_path (true: a replan's path replaces the current one only
//             when that is blocked or the new one is 2 s quicker to drive)
// A pose older than ~stale_pose (tf) stops the chair; so do scans older than
// ~stale_scans (1.0 s; 0: no check), which no longer show what is in front;
// no map yet: no motion. The goal stays: the chair goes on when they return.
// Cells under the chair's footprint count as free (it stands there).
#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "wheelchair_hw/ros_conversions.h"
#include "wheelchair_nav/costmap.h"
#include "wheelchair_nav/map_padding.h"
#include "wheelchair_nav/navigator.h"
#include "scan_observation.h"
#include "tf_pose.h"

namespace wheelchair_nav {

using wheelchair_hw::Pose2D;

class MoveBaseNodelet : public nodelet::Nodelet {
 public:
  ~MoveBaseNodelet() override {
    timer_.stop();
    if (server_) server_->shutdown();
  }

 private:
  using Server = actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>;

  void onInit() override;
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg);
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg);
  void onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void onActionGoal();
  void onPreempt();
  void onTimer(const ros::TimerEvent&);
  bool lookupPose(Pose2D& pose, double& stamp);
  void startGoal(const Pose2D& goal);  // with mutex_ held
  void takePlannedGoal(double now);    // with mutex_ held
  void rejectGoal(const Pose2D& goal, const std::string& reason);  // with mutex_ held
  void dropPlanning();                 // with mutex_ held
  void publishStatus(const std::string& text);
  void publishPlan();
  void publishCostmap();

  std::mutex mutex_;
  std::unique_ptr<Navigator> navigator_;
  std::unique_ptr<Costmap> costmap_;
  wheelchair_hw::OccupancyGrid map_;
  std::map<std::string, Costmap::Observation> observations_;  // per scan frame, newest
  wheelchair_hw::VelocityCommand velocity_;
  std::string global_frame_ = "map", base_frame_ = "base_link";
  double stale_pose_s_ = 0.5;
  double stale_scans_s_ = 1.0;
  double last_scan_ = -1.0;  // ROS time of the newest scan taken into the costmap
  double period_s_ = 0.1;
  bool has_goal_ = false;
  bool action_goal_ = false;  // the current goal came through the action
  bool moving_ = false;       // cmd_vel sent since the last stop
  std::string last_status_;
  // A new goal is planned on a thread of its own (the control timer keeps
  // running); the timer takes the plan when it is ready. Declared after
  // navigator_, so that they finish before it goes.
  std::future<Navigator::Plan> planning_;
  Pose2D planning_goal_, planning_pose_;
  std::vector<std::future<Navigator::Plan>> dropped_plans_;

  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<Server> server_;
  ros::Publisher cmd_pub_, plan_pub_, status_pub_, costmap_pub_;
  double last_costmap_ = -1e9;
  std::vector<ros::Subscriber> subs_;
  ros::Timer timer_;
};

void MoveBaseNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  Navigator::Options no;
  const std::string planner = pnh.param<std::string>("planner", "ompl");
  if (planner != "ompl" && planner != "grid" && planner != "lattice") {
    NODELET_ERROR("MoveBase: ~planner: unknown value '%s' (ompl, grid, lattice); using ompl", planner.c_str());
  }
  no.use_grid_planner = planner == "grid";
  no.use_lattice_planner = planner == "lattice";
  // Off by default here: with them on, the explore_in_sim rostest's action
  // goal failed 2 of 6 times, SLAM 0.67 m off along the small room at the
  // goal (not traced); `explore` has them on.
  no.planner.drivable = pnh.param("drivable_paths", false);
  no.lattice_fallback = pnh.param("lattice_fallback", false);
  no.keep_current_path = pnh.param("keep_current_path", no.keep_current_path);
  const bool allow_unknown = pnh.param("allow_unknown", false);
  no.grid.allow_unknown = allow_unknown;
  no.planner.allow_unknown = allow_unknown;
  stale_pose_s_ = pnh.param("stale_pose", 0.5);
  stale_scans_s_ = pnh.param("stale_scans", stale_scans_s_);
  no.stale_pose_s = stale_pose_s_;
  no.background_replans = true;  // a replan must not hold up cmd_vel
  global_frame_ = pnh.param<std::string>("global_frame", global_frame_);
  base_frame_ = pnh.param<std::string>("base_frame", base_frame_);
  const double rate = pnh.param("controller_frequency", 10.0);
  if (!(rate > 0.0 && rate <= 100.0)) {
    NODELET_ERROR("MoveBase: ~controller_frequency must be in (0, 100] Hz; using 10");
  } else {
    period_s_ = 1.0 / rate;
  }
  try {
    navigator_ = std::make_unique<Navigator>(no);
  } catch (const std::exception& e) {
    NODELET_ERROR("MoveBase: %s", e.what());
    return;
  }
  std::vector<std::string> scan_topics{"laser/scan"};
  pnh.param("scan_topics", scan_topics, scan_topics);

  tf_ = std::make_unique<tf2_ros::Buffer>();
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh);
  cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 10);
  plan_pub_ = pnh.advertise<nav_msgs::Path>("plan", 1, true);
  status_pub_ = pnh.advertise<std_msgs::String>("nav_status", 1, true);  // ~status is the action's
  costmap_pub_ = pnh.advertise<nav_msgs::OccupancyGrid>("costmap", 1, true);
  subs_.push_back(nh.subscribe("map", 1, &MoveBaseNodelet::onMap, this));
  subs_.push_back(nh.subscribe("odom", 10, &MoveBaseNodelet::onOdom, this));
  subs_.push_back(nh.subscribe("move_base_simple/goal", 1, &MoveBaseNodelet::onSimpleGoal, this));
  for (const std::string& t : scan_topics) subs_.push_back(nh.subscribe(t, 5, &MoveBaseNodelet::onScan, this));
  server_ = std::make_unique<Server>(nh, "move_base", false);
  server_->registerGoalCallback(boost::bind(&MoveBaseNodelet::onActionGoal, this));
  server_->registerPreemptCallback(boost::bind(&MoveBaseNodelet::onPreempt, this));
  server_->start();
  timer_ = nh.createTimer(ros::Duration(period_s_), &MoveBaseNodelet::onTimer, this);
  publishStatus("idle: waiting for a goal");
  NODELET_INFO("MoveBase: %s planner, %g Hz%s", planner.c_str(), 1.0 / period_s_,
               allow_unknown ? ", plans through unknown space" : "");
}

void MoveBaseNodelet::publishStatus(const std::string& text) {
  if (text == last_status_) return;
  last_status_ = text;
  std_msgs::String s;
  s.data = text;
  status_pub_.publish(s);
}

void MoveBaseNodelet::publishPlan() {
  std::vector<wheelchair_hw::StampedPose> poses;
  for (const Pose2D& p : navigator_->path()) poses.push_back({0.0, p});
  plan_pub_.publish(wheelchair_hw::toPath(poses, ros::Time::now(), global_frame_));
}

void MoveBaseNodelet::publishCostmap() {
  if (costmap_pub_.getNumSubscribers() == 0) return;
  costmap_pub_.publish(wheelchair_hw::toOccupancyGridMsg(costmap_->toOccupancyGrid(), ros::Time::now(), global_frame_));
}

void MoveBaseNodelet::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  wheelchair_hw::OccupancyGrid grid;
  try {
    grid = wheelchair_hw::fromOccupancyGridMsg(*msg);
  } catch (const std::exception& e) {
    NODELET_WARN_THROTTLE(5.0, "MoveBase: map dropped: %s", e.what());
    return;
  }
  // Grown to hold the chair: a forward LiDAR's map need not reach under it.
  Pose2D pose;
  double stamp = 0.0;
  if (lookupPose(pose, stamp)) grid = padToInclude(grid, pose.x, pose.y, 2.0);
  std::lock_guard<std::mutex> lock(mutex_);
  map_ = grid;
  try {
    makeOrUpdateCostmap(costmap_, map_);
  } catch (const std::exception& e) {
    NODELET_WARN_THROTTLE(5.0, "MoveBase: map dropped: %s", e.what());
  }
}

void MoveBaseNodelet::onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
  Costmap::Observation o;
  if (!observationFromScanMsg(*tf_, global_frame_, *msg, o)) return;  // not localised yet
  std::lock_guard<std::mutex> lock(mutex_);
  observations_[msg->header.frame_id] = std::move(o);
  last_scan_ = ros::Time::now().toSec();
}

void MoveBaseNodelet::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  velocity_ = {msg->twist.twist.linear.x, msg->twist.twist.angular.z};
}

bool MoveBaseNodelet::lookupPose(Pose2D& pose, double& stamp) {
  return lookupPose2D(*tf_, global_frame_, base_frame_, pose, stamp);
}

void MoveBaseNodelet::startGoal(const Pose2D& goal) {
  Pose2D pose;
  double stamp = 0.0;
  if (!costmap_) {
    rejectGoal(goal, "no map yet");
  } else if (!lookupPose(pose, stamp)) {
    rejectGoal(goal, "no pose: " + global_frame_ + " -> " + base_frame_ + " is not on tf");
  } else {
    // Planned on a copy of the costmap; the chair goes on with its current
    // goal (or stays stopped) meanwhile, and the timer takes the plan.
    dropPlanning();
    auto copy = std::make_shared<const Costmap>(*costmap_);
    const Navigator* nav = navigator_.get();
    planning_goal_ = goal;
    planning_pose_ = pose;
    planning_ = std::async(std::launch::async, [nav, copy, goal, pose] { return nav->planGoal(goal, pose, *copy); });
    publishStatus("planning");
  }
}

void MoveBaseNodelet::takePlannedGoal(double now) {
  const Navigator::Plan plan = planning_.get();
  std::string reason;
  if (navigator_->setGoal(planning_goal_, planning_pose_, now, plan, reason)) {
    has_goal_ = true;
    publishPlan();
    publishStatus(navigator_->state() == Navigator::State::kRecovering ? "recovering: " + reason : "following");
    return;
  }
  rejectGoal(planning_goal_, reason);
}

void MoveBaseNodelet::rejectGoal(const Pose2D& goal, const std::string& reason) {
  has_goal_ = false;
  navigator_->cancel();
  NODELET_WARN("MoveBase: goal (%.2f, %.2f) rejected: %s", goal.x, goal.y, reason.c_str());
  publishStatus("aborted: " + reason);
  if (action_goal_ && server_->isActive()) {
    server_->setAborted(move_base_msgs::MoveBaseResult(), reason);
  }
  action_goal_ = false;
}

void MoveBaseNodelet::dropPlanning() {
  if (planning_.valid()) dropped_plans_.push_back(std::move(planning_));
  dropped_plans_.erase(std::remove_if(dropped_plans_.begin(), dropped_plans_.end(),
                                      [](std::future<Navigator::Plan>& f) {
                                        return f.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
                                      }),
                       dropped_plans_.end());
}

void MoveBaseNodelet::onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!msg->header.frame_id.empty() && msg->header.frame_id != global_frame_) {
    NODELET_WARN("MoveBase: goal in frame '%s' rejected: give it in '%s'", msg->header.frame_id.c_str(),
                 global_frame_.c_str());
    return;
  }
  if (action_goal_ && server_->isActive()) server_->setPreempted(move_base_msgs::MoveBaseResult(), "a new goal");
  action_goal_ = false;
  startGoal(wheelchair_hw::fromPoseMsg(msg->pose));
}

void MoveBaseNodelet::onActionGoal() {
  const auto goal = server_->acceptNewGoal();
  std::lock_guard<std::mutex> lock(mutex_);
  action_goal_ = true;
  const auto& p = goal->target_pose;
  if (!p.header.frame_id.empty() && p.header.frame_id != global_frame_) {
    server_->setAborted(move_base_msgs::MoveBaseResult(), "give the goal in frame " + global_frame_);
    action_goal_ = false;
    return;
  }
  startGoal(wheelchair_hw::fromPoseMsg(p.pose));
}

void MoveBaseNodelet::onPreempt() {
  std::lock_guard<std::mutex> lock(mutex_);
  dropPlanning();
  navigator_->cancel();
  has_goal_ = false;
  action_goal_ = false;
  server_->setPreempted();
  publishStatus("idle: goal cancelled");
}

void MoveBaseNodelet::onTimer(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!costmap_ || !navigator_) return;
  if (planning_.valid() && planning_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    takePlannedGoal(ros::Time::now().toSec());
  }
  std::vector<Costmap::Observation> obs;
  for (const auto& kv : observations_) obs.push_back(kv.second);
  costmap_->replaceObservations(obs);

  Pose2D pose;
  double stamp = 0.0;
  const double now = ros::Time::now().toSec();
  if (now - last_costmap_ >= 1.0 || now < last_costmap_) {
    last_costmap_ = now;
    publishCostmap();
  }
  if (!lookupPose(pose, stamp)) {
    if (moving_) cmd_pub_.publish(geometry_msgs::Twist());
    moving_ = false;
    return;
  }
  // The chair off the map's edge (the map came before tf, or has not grown
  // since): grow it, so that the planners have the chair on it.
  const double margin = 2.0;
  if (!holdsWithMargin(map_, pose.x, pose.y, margin)) {
    map_ = padToInclude(map_, pose.x, pose.y, margin);
    costmap_->setMap(map_);
  }
  // The chair stands there; a recovering chair may also be touching (a map error traps it).
  costmap_->clearFootprint(pose, navigator_->state() == Navigator::State::kRecovering);
  if (!has_goal_) {
    if (moving_) cmd_pub_.publish(geometry_msgs::Twist());
    moving_ = false;
    return;
  }
  if (stale_scans_s_ > 0.0 && now - last_scan_ > stale_scans_s_) {
    if (moving_) cmd_pub_.publish(geometry_msgs::Twist());
    moving_ = false;
    publishStatus("stopped: no scan for " + std::to_string(stale_scans_s_) + " s");
    return;
  }
  const Navigator::Output out = navigator_->update(pose, stamp, velocity_, now, period_s_, *costmap_);
  geometry_msgs::Twist twist;
  twist.linear.x = out.command.linear;
  twist.angular.z = out.command.angular;
  cmd_pub_.publish(twist);
  moving_ = true;
  const bool ended = out.state == Navigator::State::kSucceeded || out.state == Navigator::State::kAborted;
  if (planning_.valid()) {
    // The previous goal goes on while the new one is planned; its end is not
    // reported (the status and the action are the new goal's).
    if (ended) has_goal_ = false;
    return;
  }
  const std::string state = Navigator::stateName(out.state);
  publishStatus(out.reason.empty() ? state : state + ": " + out.reason);
  if (ended) {
    has_goal_ = false;
    if (action_goal_ && server_->isActive()) {
      if (out.state == Navigator::State::kSucceeded) {
        server_->setSucceeded();
      } else {
        server_->setAborted(move_base_msgs::MoveBaseResult(), out.reason);
      }
    }
    action_goal_ = false;
  } else if (action_goal_ && server_->isActive()) {
    move_base_msgs::MoveBaseFeedback f;
    f.base_position.header.frame_id = global_frame_;
    f.base_position.header.stamp = ros::Time(stamp);
    f.base_position.pose = wheelchair_hw::toPoseMsg(pose);
    server_->publishFeedback(f);
  }
}

}  // namespace wheelchair_nav

PLUGINLIB_EXPORT_CLASS(wheelchair_nav::MoveBaseNodelet, nodelet::Nodelet)
