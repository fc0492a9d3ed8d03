// Checks the Hw nodelet on the sim driver backend from outside (hw_sim_backend.test):
// LaserScans of the small room in the right frame, odometry from the simulated
// encoders that follows cmd_vel, the range to the wall behind growing by the
// distance driven, and the watchdog stopping the chair when cmd_vel stops.
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>

#include <cmath>
#include <functional>
#include <mutex>
#include <string>
#include <vector>
#include <algorithm>

namespace {

double wallNow() { return ros::WallTime::now().toSec(); }

bool waitFor(const std::function<bool()>& done, double timeout_s) {
  const double end = wallNow() + timeout_s;
  while (wallNow() < end) {
    if (done()) return true;
    ros::WallDuration(0.01).sleep();
  }
  return done();
}

class HwSimBackend : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle pnh("~");
    pnh.param<std::string>("scan_topic", scan_topic_, "laser/scan");
    pnh.param<std::string>("frame", frame_, "laser_link");
    pnh.param("beams", beams_, 720);
    scan_sub_ = nh_.subscribe(scan_topic_, 10, &HwSimBackend::onScan, this);
    odom_sub_ = nh_.subscribe("odom", 100, &HwSimBackend::onOdom, this);
    cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 10);
  }

  void onScan(const sensor_msgs::LaserScan::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    scan_ = *m;
    ++scans_;
  }
  void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    odom_ = *m;
    ++odoms_;
  }
  // Median of the beams within 3 degrees of straight behind (the wall ahead
  // of the small room's start is beyond the 12 m range).
  double rearRange() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<float> r;
    for (std::size_t i = 0; i < scan_.ranges.size(); ++i) {
      const double a = scan_.angle_min + i * scan_.angle_increment;
      if (std::fabs(std::fabs(a) - M_PI) < 3.0 * M_PI / 180.0 && std::isfinite(scan_.ranges[i])) {
        r.push_back(scan_.ranges[i]);
      }
    }
    if (r.empty()) return NAN;
    std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
    return r[r.size() / 2];
  }
  nav_msgs::Odometry odom() {
    std::lock_guard<std::mutex> lock(mutex_);
    return odom_;
  }
  int scans() {
    std::lock_guard<std::mutex> lock(mutex_);
    return scans_;
  }
  int odoms() {
    std::lock_guard<std::mutex> lock(mutex_);
    return odoms_;
  }
  // Publishes cmd_vel at 20 Hz for `seconds`.
  void drive(double linear, double seconds) {
    geometry_msgs::Twist t;
    t.linear.x = linear;
    const double end = wallNow() + seconds;
    while (wallNow() < end) {
      cmd_pub_.publish(t);
      ros::WallDuration(0.05).sleep();
    }
  }

  ros::NodeHandle nh_;
  std::string scan_topic_, frame_;
  int beams_ = 0;
  ros::Subscriber scan_sub_, odom_sub_;
  ros::Publisher cmd_pub_;
  std::mutex mutex_;
  sensor_msgs::LaserScan scan_;
  nav_msgs::Odometry odom_;
  int scans_ = 0, odoms_ = 0;
};

TEST_F(HwSimBackend, ScansAndOdometryFollowTheCommands) {
  ASSERT_TRUE(waitFor([&] { return scans() > 2 && odoms() > 10; }, 30.0)) << "no scans or odometry from Hw";
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_EQ(scan_.header.frame_id, frame_);
    EXPECT_EQ(static_cast<int>(scan_.ranges.size()), beams_);
    EXPECT_EQ(odom_.header.frame_id, "odom");
    EXPECT_EQ(odom_.child_frame_id, "base_link");
  }
  // Standing still: the simulated encoders do not move.
  const nav_msgs::Odometry still = odom();
  EXPECT_NEAR(still.pose.pose.position.x, 0.0, 1e-3);
  const double before = rearRange();
  ASSERT_TRUE(std::isfinite(before));

  // Scans come at about 10 Hz of wall time.
  const int n0 = scans();
  ros::WallDuration(1.0).sleep();
  EXPECT_NEAR(scans() - n0, 10, 3);

  drive(0.3, 2.0);  // 0.6 s up to 0.3 m/s, 1.4 s at it: about 0.51 m
  const nav_msgs::Odometry moving = odom();
  EXPECT_NEAR(moving.twist.twist.linear.x, 0.3, 0.05);
  EXPECT_GT(moving.pose.pose.position.x, 0.35);
  EXPECT_NEAR(moving.pose.pose.position.y, 0.0, 0.02);

  // The watchdog: no cmd_vel for 0.25 s, then 0.6 s of braking.
  ros::WallDuration(1.5).sleep();
  const nav_msgs::Odometry stopped = odom();
  EXPECT_NEAR(stopped.twist.twist.linear.x, 0.0, 0.01);
  ros::WallDuration(0.3).sleep();  // a scan from the stopped chair
  const double after = rearRange();
  ASSERT_TRUE(std::isfinite(after));
  // The wall behind is further by what the odometry says was driven (no noise here).
  EXPECT_NEAR(after - before, stopped.pose.pose.position.x, 0.08);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_hw_sim_backend");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
