// Checks the exploration of the small room from outside (explore_small_room.test):
// the Explore nodelet reports that no frontier is left that it can get to,
// SLAM's /map then shows the room's free floor with no frontier inside the room, and the chair never touched a wall on the way (the
// simulator's ground truth stays inside the room, clear of its walls). Then
// the MoveBase action, as a move_base client uses it: a goal in the room
// succeeds with the chair there, a goal in a wall is aborted with the reason.
#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <ros/topic.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace {

// SLAM's largest error while it runs: /slam/pose against the latest ground
// truth (the map frame is at the world's (-6, 0)).
class SlamErrorWatch {
 public:
  explicit SlamErrorWatch(ros::NodeHandle& nh) {
    truth_ = nh.subscribe<nav_msgs::Odometry>("/ground_truth", 100, [this](const nav_msgs::Odometry::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      x_ = m->pose.pose.position.x;
      y_ = m->pose.pose.position.y;
    });
    slam_ = nh.subscribe<geometry_msgs::PoseStamped>("/slam/pose", 100, [this](const geometry_msgs::PoseStamped::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      const double e = std::hypot(m->pose.position.x - 6.0 - x_, m->pose.position.y - y_);
      if (std::isfinite(e)) largest_ = std::max(largest_, e);
    });
  }
  double largest() {
    std::lock_guard<std::mutex> lock(mutex_);
    return largest_;
  }

 private:
  std::mutex mutex_;
  double x_ = NAN, y_ = NAN, largest_ = 0.0;
  ros::Subscriber truth_, slam_;
};

TEST(ExploreSmallRoom, ExploresUntilNoFrontierIsLeft) {
  ros::NodeHandle nh, pnh("~");
  const std::string status_topic = pnh.param<std::string>("status_topic", "/explore/status");
  std::mutex mutex;
  std::vector<std::string> statuses;
  nav_msgs::OccupancyGrid map;
  bool have_map = false;
  double min_x = 1e9, max_x = -1e9, max_abs_y = 0.0;
  ros::Subscriber s1 = nh.subscribe<std_msgs::String>(status_topic, 100, [&](const std_msgs::String::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    statuses.push_back(m->data);
  });
  ros::Subscriber s2 = nh.subscribe<nav_msgs::OccupancyGrid>("/map", 1, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    map = *m;
    have_map = true;
  });
  SlamErrorWatch slam_error(nh);
  ros::Subscriber s3 = nh.subscribe<nav_msgs::Odometry>("/ground_truth", 100, [&](const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    min_x = std::min(min_x, m->pose.pose.position.x);
    max_x = std::max(max_x, m->pose.pose.position.x);
    max_abs_y = std::max(max_abs_y, std::fabs(m->pose.pose.position.y));
  });
  nav_msgs::OccupancyGrid costmap;
  ros::Subscriber s4 = nh.subscribe<nav_msgs::OccupancyGrid>("/move_base/costmap", 1, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    costmap = *m;
  });
  const double end = ros::WallTime::now().toSec() + 200.0;
  bool done = false;
  while (!done && ros::WallTime::now().toSec() < end) {
    ros::WallDuration(0.2).sleep();
    std::lock_guard<std::mutex> lock(mutex);
    for (const std::string& s : statuses) done = done || s.rfind("exploration done", 0) == 0;
  }
  ros::WallDuration(3.0).sleep();  // the last map
  std::lock_guard<std::mutex> lock(mutex);
  RecordProperty("slam_error_max_m", std::to_string(slam_error.largest()));
  ASSERT_TRUE(done) << "no 'exploration done' on " << status_topic << " (last: "
                    << (statuses.empty() ? "none" : statuses.back()) << ")";
  // It ended because no frontier was left that the chair could get to (not
  // by a time limit or an error).
  bool ended_on_frontiers = false;
  for (const std::string& s : statuses) {
    ended_on_frontiers = ended_on_frontiers || s.rfind("exploration done: no frontier", 0) == 0;
  }
  EXPECT_TRUE(ended_on_frontiers) << "last status: " << statuses.back();
  ASSERT_TRUE(have_map);
  // And nothing of the room is left to explore: no frontier (unknown cells
  // next to mapped floor, 8-connected, as large as the explorer's smallest,
  // 0.5 m) inside the room. Frontiers may be left beyond the walls, where a
  // heading error of SLAM drew a stretch of a 20 m wall a second time (then
  // the status says "no frontier with a reachable goal left").
  const int w = static_cast<int>(map.info.width), h = static_cast<int>(map.info.height);
  auto at = [&](int x, int y) { return map.data[static_cast<std::size_t>(y) * w + x]; };
  auto freeCell = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h && at(x, y) >= 0 && at(x, y) < 50; };
  auto frontierCell = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < w && y < h && at(x, y) < 0 &&
           (freeCell(x + 1, y) || freeCell(x - 1, y) || freeCell(x, y + 1) || freeCell(x, y - 1));
  };
  std::vector<uint8_t> seen(map.data.size(), 0);
  int inside = 0, beyond = 0;
  std::string first_inside;
  for (int y0 = 0; y0 < h; ++y0) {
    for (int x0 = 0; x0 < w; ++x0) {
      if (seen[static_cast<std::size_t>(y0) * w + x0] || !frontierCell(x0, y0)) continue;
      std::vector<std::pair<int, int>> group{{x0, y0}};
      seen[static_cast<std::size_t>(y0) * w + x0] = 1;
      double sum_x = 0.0, sum_y = 0.0;
      for (std::size_t k = 0; k < group.size(); ++k) {
        const auto [x, y] = group[k];
        sum_x += x;
        sum_y += y;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (!frontierCell(nx, ny) || seen[static_cast<std::size_t>(ny) * w + nx]) continue;
            seen[static_cast<std::size_t>(ny) * w + nx] = 1;
            group.emplace_back(nx, ny);
          }
        }
      }
      if (group.size() * map.info.resolution < 0.5) continue;
      // The group's centroid in the world (the map frame is at the world's (-6, 0)).
      const double wx = map.info.origin.position.x + (sum_x / group.size() + 0.5) * map.info.resolution - 6.0;
      const double wy = map.info.origin.position.y + (sum_y / group.size() + 0.5) * map.info.resolution;
      if (std::fabs(wx) < 10.0 - 0.1 && std::fabs(wy) < 4.0 - 0.1) {  // (not on a wall's face)
        if (inside++ == 0) first_inside = "(" + std::to_string(wx) + ", " + std::to_string(wy) + ")";
      } else {
        ++beyond;
      }
    }
  }
  RecordProperty("frontiers_inside_the_room", std::to_string(inside));
  RecordProperty("frontiers_beyond_the_walls", std::to_string(beyond));
  EXPECT_EQ(inside, 0) << "a frontier inside the room, the first at " << first_inside
                       << " in the world; last status: " << statuses.back();
  // The room's floor: 20 x 8 m less the chair's own blind spots; at 5 cm, 64,000 cells.
  int free_cells = 0;
  for (int8_t v : map.data) free_cells += v >= 0 && v < 50 ? 1 : 0;
  const double free_m2 = free_cells * map.info.resolution * map.info.resolution;
  RecordProperty("free_m2", std::to_string(free_m2));
  EXPECT_GT(free_m2, 0.9 * 160.0);
  EXPECT_LT(free_m2, 1.05 * 160.0 + 10.0);
  // MoveBase's costmap for rviz: the map's walls lethal, inflated round them, free in the middle.
  ASSERT_GT(costmap.info.width, 0u);
  int lethal = 0, inflated = 0, free_cost = 0;
  for (int8_t v : costmap.data) {
    lethal += v == 100;
    inflated += v > 0 && v < 99;
    free_cost += v == 0;
  }
  EXPECT_GT(lethal, 0);
  EXPECT_GT(inflated, 0);
  EXPECT_GT(free_cost * costmap.info.resolution * costmap.info.resolution, 0.5 * 160.0);
  // It moved (the 18 m LiDAR sees most of the room from near the start, so
  // little driving is needed), and stayed off the side walls.
  EXPECT_GT(max_x - min_x, 0.3);
  EXPECT_LT(max_abs_y, 4.0 - 0.3);
}

// Runs after the exploration (gtest keeps the order): the map is complete.
TEST(ExploreSmallRoom, MoveBaseActionGoalsSucceedOrAbortWithAReason) {
  ros::NodeHandle nh;
  std::mutex mutex;
  std::vector<std::string> statuses;
  ros::Subscriber sub = nh.subscribe<std_msgs::String>("/move_base/nav_status", 100, [&](const std_msgs::String::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    statuses.push_back(m->data);
  });
  SlamErrorWatch slam_error(nh);  // during the drive, for a failure's message
  auto history = [&] {
    std::string h = "\n  largest SLAM error on the way " + std::to_string(slam_error.largest()) + " m";
    std::lock_guard<std::mutex> lock(mutex);
    for (const std::string& s : statuses) h += "\n  " + s;
    return h;
  };
  actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction> client("move_base", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(10.0)));
  // A goal 5 m along the room's axis from where exploration left the chair,
  // towards the far end. The map frame starts at the start pose (-6, 0, 0) of
  // the world; the room is 20 x 8 m round the world's origin.
  nav_msgs::Odometry::ConstPtr here = ros::topic::waitForMessage<nav_msgs::Odometry>("/ground_truth", ros::Duration(5.0));
  ASSERT_TRUE(here);
  const double hx = here->pose.pose.position.x;
  const double wx = hx > 0.0 ? hx - 5.0 : hx + 5.0, wy = 1.0;  // the goal in the world
  move_base_msgs::MoveBaseGoal goal;
  goal.target_pose.header.frame_id = "map";
  goal.target_pose.pose.position.x = wx + 6.0;
  goal.target_pose.pose.position.y = wy;
  goal.target_pose.pose.orientation.w = 1.0;
  client.sendGoal(goal);
  const ros::Time sent = ros::Time::now();
  ASSERT_TRUE(client.waitForResult(ros::Duration(300.0))) << "no result within 300 s of sim time:" << history();
  RecordProperty("action_goal_sim_s", std::to_string((ros::Time::now() - sent).toSec()));
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::SUCCEEDED) << client.getState().getText() << history();
  RecordProperty("nav_status_history", history());
  RecordProperty("slam_error_max_on_the_way_m", std::to_string(slam_error.largest()));
  {
    // The simulator's ground truth is at the goal, within the goal tolerance
    // (0.2 m, judged on the SLAM pose) plus SLAM's error after the drive.
    nav_msgs::Odometry::ConstPtr truth = ros::topic::waitForMessage<nav_msgs::Odometry>("/ground_truth", ros::Duration(5.0));
    ASSERT_TRUE(truth);
    // Recorded for a failure: SLAM's pose (map frame) and the truth (world frame, map + (-6, 0)).
    auto slam = ros::topic::waitForMessage<geometry_msgs::PoseStamped>("/slam/pose", ros::Duration(5.0));
    char poses[200];
    std::snprintf(poses, sizeof poses, "slam (%.3f, %.3f), truth (%.3f, %.3f), goal in map (%.3f, %.3f), from x %.3f",
                  slam ? slam->pose.position.x : NAN, slam ? slam->pose.position.y : NAN, truth->pose.pose.position.x,
                  truth->pose.pose.position.y, wx + 6.0, wy, hx);
    RecordProperty("poses_at_goal", poses);
    EXPECT_NEAR(truth->pose.pose.position.x, wx, 0.5) << poses << history();
    EXPECT_NEAR(truth->pose.pose.position.y, wy, 0.5) << poses;
  }

  goal.target_pose.pose.position.x = 16.05;  // in the east wall (x = 10 in the world)
  goal.target_pose.pose.position.y = 0.0;
  client.sendGoal(goal);
  ASSERT_TRUE(client.waitForResult(ros::Duration(30.0)));
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::ABORTED);
  EXPECT_FALSE(client.getState().getText().empty());
  RecordProperty("abort_reason", client.getState().getText());
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_explore_small_room");
  ros::AsyncSpinner spinner(2);  // the subscriptions' and the action client's callbacks
  spinner.start();
  const int result = RUN_ALL_TESTS();
  ros::shutdown();
  return result;
}
