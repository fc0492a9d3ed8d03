// The Controller nodelet: regulated pure pursuit along the GlobalPlanner's
// plan, as move_base's local planner, with the Costmap nodelet's costmap (the
// live scans in it) for the obstacle check of the arc ahead. It stops at the
// goal, in front of an obstacle, and when the pose is stale; recovery is
// MoveBase's (the Navigator), not this part's.
//
// Subscribes  plan (nav_msgs/Path in the map frame; an empty one stops the
//             chair), costmap (nav_msgs/OccupancyGrid from the Costmap nodelet)
// Publishes   cmd_vel (geometry_msgs/Twist) at ~controller_frequency while it
//             has a plan, one zero command when it stops; ~status
//             (std_msgs/String, latched): following, rotating to the goal, goal
//             reached, blocked: reason, stopped: reason
// Parameters  ~controller_frequency (10 Hz), ~stale_pose (0.5 s),
//             ~stale_costmap (1.0 s: an older costmap, whose live scans no longer
//             show what is in front, stops the chair; 0: no check),
//             ~global_frame (map), ~base_frame (base_link)
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "wheelchair_hw/ros_conversions.h"
#include "wheelchair_hw/wheelchair_model.h"
#include "wheelchair_nav/pure_pursuit_controller.h"
#include "received_costmap.h"
#include "tf_pose.h"

namespace wheelchair_nav {

using wheelchair_hw::Pose2D;

class ControllerNodelet : public nodelet::Nodelet {
 public:
  ~ControllerNodelet() override { timer_.stop(); }

 private:
  void onInit() override;
  void onPlan(const nav_msgs::Path::ConstPtr& msg);
  void onCostmap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onTimer(const ros::TimerEvent&);
  void stop(const std::string& status);  // with mutex_ held
  void publishStatus(const std::string& text);

  std::mutex mutex_;
  std::unique_ptr<PurePursuitController> controller_;
  ReceivedCostmap costmap_;
  bool has_path_ = false;
  bool moving_ = false;
  wheelchair_hw::VelocityCommand last_command_;
  std::string global_frame_ = "map", base_frame_ = "base_link";
  double period_s_ = 0.1;
  double stale_pose_s_ = 0.5;
  double stale_costmap_s_ = 1.0;
  double costmap_received_ = -1.0;  // ROS time the last costmap came
  std::string last_status_;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher cmd_pub_, status_pub_;
  ros::Subscriber plan_sub_, costmap_sub_;
  ros::Timer timer_;
};

void ControllerNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  global_frame_ = pnh.param<std::string>("global_frame", global_frame_);
  base_frame_ = pnh.param<std::string>("base_frame", base_frame_);
  stale_pose_s_ = pnh.param("stale_pose", stale_pose_s_);
  stale_costmap_s_ = pnh.param("stale_costmap", stale_costmap_s_);
  const double rate = pnh.param("controller_frequency", 10.0);
  if (!(rate > 0.0 && rate <= 100.0)) {
    NODELET_ERROR("Controller: ~controller_frequency must be in (0, 100] Hz; using 10");
  } else {
    period_s_ = 1.0 / rate;
  }
  controller_ = std::make_unique<PurePursuitController>(
      PurePursuitController::Options::fromModel(wheelchair_hw::WheelchairModel()));
  tf_ = std::make_unique<tf2_ros::Buffer>();
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh);
  cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 10);
  status_pub_ = pnh.advertise<std_msgs::String>("status", 1, true);
  plan_sub_ = nh.subscribe("plan", 1, &ControllerNodelet::onPlan, this);
  costmap_sub_ = nh.subscribe("costmap", 1, &ControllerNodelet::onCostmap, this);
  timer_ = nh.createTimer(ros::Duration(period_s_), &ControllerNodelet::onTimer, this);
  publishStatus("idle: waiting for a plan");
  NODELET_INFO("Controller: %g Hz", 1.0 / period_s_);
}

void ControllerNodelet::publishStatus(const std::string& text) {
  if (text == last_status_) return;
  last_status_ = text;
  std_msgs::String s;
  s.data = text;
  status_pub_.publish(s);
}

void ControllerNodelet::stop(const std::string& status) {
  if (moving_) cmd_pub_.publish(geometry_msgs::Twist());
  moving_ = false;
  last_command_ = wheelchair_hw::VelocityCommand();
  publishStatus(status);
}

void ControllerNodelet::onPlan(const nav_msgs::Path::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!msg->header.frame_id.empty() && msg->header.frame_id != global_frame_) {
    NODELET_WARN("Controller: plan in frame '%s' ignored: give it in '%s'", msg->header.frame_id.c_str(),
                 global_frame_.c_str());
    return;
  }
  std::vector<Pose2D> path;
  for (const auto& p : msg->poses) path.push_back(wheelchair_hw::fromPoseMsg(p.pose));
  has_path_ = !path.empty();
  if (!has_path_) {
    controller_->clear();
    stop("stopped: empty plan");
    return;
  }
  controller_->setPath(std::move(path));
  publishStatus("following");
}

void ControllerNodelet::onCostmap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string error;
  if (!costmap_.update(*msg, error)) {
    NODELET_WARN_THROTTLE(5.0, "Controller: costmap dropped: %s", error.c_str());
    return;
  }
  costmap_received_ = ros::Time::now().toSec();
}

void ControllerNodelet::onTimer(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!has_path_) return;
  Pose2D pose;
  double stamp = 0.0;
  const double now = ros::Time::now().toSec();
  if (!lookupPose2D(*tf_, global_frame_, base_frame_, pose, stamp)) {
    stop("stopped: no pose: " + global_frame_ + " -> " + base_frame_ + " is not on tf");
    return;
  }
  if (now - stamp > stale_pose_s_) {
    stop("stopped: stale pose");
    return;
  }
  if (!costmap_.get()) {
    stop("stopped: no costmap yet");
    return;
  }
  if (stale_costmap_s_ > 0.0 && now - costmap_received_ > stale_costmap_s_) {
    stop("stopped: costmap is stale");
    return;
  }
  const PurePursuitController::Output out = controller_->compute(pose, last_command_, period_s_, costmap_.get());
  switch (out.status) {
    case PurePursuitController::Status::kGoalReached:
      has_path_ = false;
      controller_->clear();
      stop("goal reached");
      return;
    case PurePursuitController::Status::kBlocked:
      stop("blocked: " + out.reason);
      return;
    case PurePursuitController::Status::kNoPath:
      has_path_ = false;
      stop("stopped: " + out.reason);
      return;
    case PurePursuitController::Status::kFollowing:
    case PurePursuitController::Status::kRotatingToGoal:
      break;
  }
  geometry_msgs::Twist twist;
  twist.linear.x = out.command.linear;
  twist.angular.z = out.command.angular;
  cmd_pub_.publish(twist);
  moving_ = true;
  last_command_ = out.command;
  publishStatus(out.status == PurePursuitController::Status::kRotatingToGoal ? "rotating to the goal" : "following");
}

}  // namespace wheelchair_nav

PLUGINLIB_EXPORT_CLASS(wheelchair_nav::ControllerNodelet, nodelet::Nodelet)
