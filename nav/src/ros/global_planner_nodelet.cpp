// The GlobalPlanner nodelet: OMPL (or the grid planner) on the Costmap
// nodelet's costmap, as move_base's global planner offers it.
//
// Subscribes  costmap (nav_msgs/OccupancyGrid from the Costmap nodelet),
//             ~goal (geometry_msgs/PoseStamped in the map frame: planned from
//             the chair's pose on tf)
// Service     ~make_plan (nav_msgs/GetPlan): start and goal in the map frame;
//             a start without a frame is the chair's pose. No path: an empty
//             plan, and the reason on ~status and in the log.
// Publishes   plan (nav_msgs/Path, latched: the plan of the last ~goal, empty
//             when it failed), ~status (std_msgs/String, latched)
// Parameters  ~planner ompl | grid (ompl), ~algorithm rrt_star |
//             informed_rrt_star | prm_star, ~space se2 | reeds_shepp | dubins,
//             ~time_limit (0.5 s), ~allow_unknown (false), ~global_frame (map),
//             ~base_frame (base_link)
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/GetPlan.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "wheelchair_hw/ros_conversions.h"
#include "wheelchair_nav/grid_planner.h"
#include "wheelchair_nav/ompl_planner.h"
#include "received_costmap.h"
#include "tf_pose.h"

namespace wheelchair_nav {

using wheelchair_hw::Pose2D;

class GlobalPlannerNodelet : public nodelet::Nodelet {
 private:
  struct Plan {
    bool ok = false;
    std::string reason;
    std::vector<Pose2D> path;
    double time_s = 0.0;
  };

  void onInit() override;
  void onCostmap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  bool onMakePlan(nav_msgs::GetPlan::Request& request, nav_msgs::GetPlan::Response& response);
  // Plans from `start` (or the chair's pose when use_tf) to `goal`; logs and
  // publishes ~status.
  Plan plan(const Pose2D& start, bool use_tf, const Pose2D& goal);
  nav_msgs::Path toPathMsg(const std::vector<Pose2D>& path) const;
  void publishStatus(const std::string& text);

  std::mutex mutex_;  // the costmap
  std::mutex plan_mutex_;  // one plan at a time
  ReceivedCostmap costmap_;
  std::unique_ptr<OmplPlanner> ompl_;
  std::unique_ptr<GridPlanner> grid_;
  std::string global_frame_ = "map", base_frame_ = "base_link";
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher plan_pub_, status_pub_;
  ros::Subscriber costmap_sub_, goal_sub_;
  ros::ServiceServer make_plan_;
};

void GlobalPlannerNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  global_frame_ = pnh.param<std::string>("global_frame", global_frame_);
  base_frame_ = pnh.param<std::string>("base_frame", base_frame_);
  const std::string planner = pnh.param<std::string>("planner", "ompl");
  const bool allow_unknown = pnh.param("allow_unknown", false);
  try {
    if (planner == "grid") {
      GridPlanner::Options o;
      o.allow_unknown = allow_unknown;
      grid_ = std::make_unique<GridPlanner>(o);
    } else {
      if (planner != "ompl") {
        NODELET_ERROR("GlobalPlanner: ~planner: unknown value '%s' (ompl, grid); using ompl", planner.c_str());
      }
      OmplPlanner::Options o;
      o.allow_unknown = allow_unknown;
      o.algorithm = OmplPlanner::algorithmByName(pnh.param<std::string>("algorithm", "rrt_star"));
      o.space = OmplPlanner::spaceByName(pnh.param<std::string>("space", "se2"));
      o.time_limit_s = pnh.param("time_limit", o.time_limit_s);
      ompl_ = std::make_unique<OmplPlanner>(o);
    }
  } catch (const std::exception& e) {
    NODELET_FATAL("GlobalPlanner: %s", e.what());
    return;
  }
  tf_ = std::make_unique<tf2_ros::Buffer>();
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh);
  plan_pub_ = nh.advertise<nav_msgs::Path>("plan", 1, true);
  status_pub_ = pnh.advertise<std_msgs::String>("status", 1, true);
  costmap_sub_ = nh.subscribe("costmap", 1, &GlobalPlannerNodelet::onCostmap, this);
  goal_sub_ = pnh.subscribe("goal", 1, &GlobalPlannerNodelet::onGoal, this);
  make_plan_ = pnh.advertiseService("make_plan", &GlobalPlannerNodelet::onMakePlan, this);
  publishStatus("idle: waiting for a goal");
  NODELET_INFO("GlobalPlanner: %s planner%s", grid_ ? "grid" : "ompl",
               allow_unknown ? ", plans through unknown space" : "");
}

void GlobalPlannerNodelet::publishStatus(const std::string& text) {
  std_msgs::String s;
  s.data = text;
  status_pub_.publish(s);
}

void GlobalPlannerNodelet::onCostmap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string error;
  if (!costmap_.update(*msg, error)) NODELET_WARN_THROTTLE(5.0, "GlobalPlanner: costmap dropped: %s", error.c_str());
}

nav_msgs::Path GlobalPlannerNodelet::toPathMsg(const std::vector<Pose2D>& path) const {
  std::vector<wheelchair_hw::StampedPose> poses;
  for (const Pose2D& p : path) poses.push_back({0.0, p});
  return wheelchair_hw::toPath(poses, ros::Time::now(), global_frame_);
}

GlobalPlannerNodelet::Plan GlobalPlannerNodelet::plan(const Pose2D& given_start, bool use_tf, const Pose2D& goal) {
  std::lock_guard<std::mutex> one_at_a_time(plan_mutex_);
  Plan out;
  Pose2D start = given_start;
  double stamp = 0.0;
  if (!ompl_ && !grid_) {
    out.reason = "not configured (see the error at start)";
  } else if (use_tf && !lookupPose2D(*tf_, global_frame_, base_frame_, start, stamp)) {
    out.reason = "no pose: " + global_frame_ + " -> " + base_frame_ + " is not on tf";
  } else {
    // A copy: planning takes up to the time limit, and costmaps keep coming.
    std::unique_ptr<Costmap> costmap;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (costmap_.get()) costmap = std::make_unique<Costmap>(*costmap_.get());
    }
    if (!costmap) {
      out.reason = "no costmap yet";
    } else if (ompl_) {
      const OmplPlanner::Result r = ompl_->plan(*costmap, start, goal);
      out = {r.ok, r.reason, r.path, r.time_s};
    } else {
      const GridPlanner::Result r = grid_->plan(*costmap, start, goal);
      out = {r.ok, r.reason, r.path, r.time_s};
    }
  }
  char text[160];
  if (out.ok) {
    std::snprintf(text, sizeof(text), "planned: (%.2f, %.2f) -> (%.2f, %.2f), %zu poses in %.3f s", start.x, start.y,
                  goal.x, goal.y, out.path.size(), out.time_s);
    publishStatus(text);
  } else {
    std::snprintf(text, sizeof(text), "(%.2f, %.2f) -> (%.2f, %.2f)", start.x, start.y, goal.x, goal.y);
    NODELET_WARN("GlobalPlanner: no plan %s: %s", text, out.reason.c_str());
    publishStatus("failed: " + out.reason);
  }
  return out;
}

void GlobalPlannerNodelet::onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  if (!msg->header.frame_id.empty() && msg->header.frame_id != global_frame_) {
    const std::string why = "goal in frame '" + msg->header.frame_id + "': give it in '" + global_frame_ + "'";
    NODELET_WARN("GlobalPlanner: %s", why.c_str());
    publishStatus("failed: " + why);
    plan_pub_.publish(toPathMsg({}));
    return;
  }
  const Plan p = plan(Pose2D(), true, wheelchair_hw::fromPoseMsg(msg->pose));
  plan_pub_.publish(toPathMsg(p.ok ? p.path : std::vector<Pose2D>()));
}

bool GlobalPlannerNodelet::onMakePlan(nav_msgs::GetPlan::Request& request, nav_msgs::GetPlan::Response& response) {
  for (const geometry_msgs::PoseStamped* p : {&request.start, &request.goal}) {
    if (!p->header.frame_id.empty() && p->header.frame_id != global_frame_) {
      const std::string why = "pose in frame '" + p->header.frame_id + "': give it in '" + global_frame_ + "'";
      NODELET_WARN("GlobalPlanner: make_plan: %s", why.c_str());
      publishStatus("failed: " + why);
      response.plan = toPathMsg({});
      return true;
    }
  }
  const bool use_tf = request.start.header.frame_id.empty();
  const Plan p = plan(wheelchair_hw::fromPoseMsg(request.start.pose), use_tf, wheelchair_hw::fromPoseMsg(request.goal.pose));
  response.plan = toPathMsg(p.ok ? p.path : std::vector<Pose2D>());
  return true;
}

}  // namespace wheelchair_nav

PLUGINLIB_EXPORT_CLASS(wheelchair_nav::GlobalPlannerNodelet, nodelet::Nodelet)
