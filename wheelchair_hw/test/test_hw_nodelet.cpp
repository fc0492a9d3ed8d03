// Checks the Hw nodelet from outside (started by hw_nodelet.test on the RPLidar
// and SLCAN emulators, with the Slam nodelet on its scans): LaserScans with the
// right frame and beams, odometry that follows cmd_vel, the watchdog and the
// e-stop zeroing the wheels, and SLAM's /map and map -> odom from those scans.
// Every wait is in wall-clock seconds and generous: the machine may be loaded.
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nodelet/NodeletLoad.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Bool.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "wheelchair_hw/lcm_log_reader.h"
#include "wheelchair_hw/lcm_messages.h"
#include "wheelchair_hw/rplidar_decoder.h"

#include <cmath>
#include <map>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace {

constexpr double kFirstMessageS = 25.0;  // device open + first revolution on a loaded machine
constexpr double kStoppedSpeed = 0.03;   // m/s: about one encoder tick per 10 ms frame

double wallNow() { return ros::WallTime::now().toSec(); }

// Polls `done` until it holds or `timeout_s` passes; true when it held.
bool waitFor(const std::function<bool()>& done, double timeout_s) {
  const double end = wallNow() + timeout_s;
  while (wallNow() < end) {
    if (done()) return true;
    ros::WallDuration(0.01).sleep();
  }
  return done();
}

struct OdomSample;
double forwardSpeed(const std::vector<OdomSample>& odom, double from, double to);
double travel(const std::vector<OdomSample>& odom, double from, double to);

struct OdomSample {
  double received = 0.0;  // wall s
  double stamp = 0.0;     // header
  double x = 0.0, y = 0.0;
  double linear = 0.0, angular = 0.0;
};

// Odometry speeds are judged from the pose over a window, not from single
// twists: the base stamps encoder readings when it reads them, so on a loaded
// machine a burst of queued frames shows as a spike in one twist.

// Mean forward speed (m/s, by the stamps) of the samples received in [from, to] (wall s).
double forwardSpeed(const std::vector<OdomSample>& odom, double from, double to) {
  const OdomSample* first = nullptr;
  const OdomSample* last = nullptr;
  for (const OdomSample& s : odom) {
    if (s.received < from || s.received > to) continue;
    if (!first) first = &s;
    last = &s;
  }
  if (!first || last->stamp <= first->stamp) return 0.0;
  return (last->x - first->x) / (last->stamp - first->stamp);
}

// Largest distance (m) from the first sample received in [from, to] to any other.
double travel(const std::vector<OdomSample>& odom, double from, double to) {
  const OdomSample* first = nullptr;
  double d = 0.0;
  for (const OdomSample& s : odom) {
    if (s.received < from || s.received > to) continue;
    if (!first) first = &s;
    d = std::max(d, std::hypot(s.x - first->x, s.y - first->y));
  }
  return d;
}

// What the topics carry, kept by the spinner thread.
class Topics {
 public:
  explicit Topics(ros::NodeHandle& nh, const std::string& scan_topic) {
    scan_sub_ = nh.subscribe(scan_topic, 10, &Topics::onScan, this);
    odom_sub_ = nh.subscribe("odom", 100, &Topics::onOdom, this);
    map_sub_ = nh.subscribe("/map", 1, &Topics::onMap, this);
    log_sub_ = nh.subscribe("/rosout", 100, &Topics::onLog, this);
  }

  // ERROR (or FATAL) log lines seen so far.
  std::vector<std::string> errors() {
    std::lock_guard<std::mutex> lock(mutex_);
    return errors_;
  }

  std::vector<sensor_msgs::LaserScan> scans() {
    std::lock_guard<std::mutex> lock(mutex_);
    return scans_;
  }
  std::vector<OdomSample> odom() {
    std::lock_guard<std::mutex> lock(mutex_);
    return odom_;
  }
  bool lastOdom(nav_msgs::Odometry& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!have_odom_) return false;
    out = last_odom_;
    return true;
  }
  bool map(nav_msgs::OccupancyGrid& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!have_map_) return false;
    out = map_;
    return true;
  }

 private:
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (scans_.size() < 50) scans_.push_back(*msg);
  }
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_odom_ = *msg;
    have_odom_ = true;
    odom_.push_back({wallNow(), msg->header.stamp.toSec(), msg->pose.pose.position.x, msg->pose.pose.position.y, msg->twist.twist.linear.x,
                     msg->twist.twist.angular.z});
  }
  void onLog(const rosgraph_msgs::Log::ConstPtr& msg) {
    if (msg->level < rosgraph_msgs::Log::ERROR) return;
    std::lock_guard<std::mutex> lock(mutex_);
    errors_.push_back(msg->name + ": " + msg->msg);
  }
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    map_ = *msg;
    have_map_ = true;
  }

  std::mutex mutex_;
  std::vector<sensor_msgs::LaserScan> scans_;
  std::vector<OdomSample> odom_;
  nav_msgs::Odometry last_odom_;
  bool have_odom_ = false;
  nav_msgs::OccupancyGrid map_;
  bool have_map_ = false;
  std::vector<std::string> errors_;
  ros::Subscriber scan_sub_, odom_sub_, map_sub_, log_sub_;
};

class HwNodeletTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    nh_ = std::make_unique<ros::NodeHandle>();
    ros::NodeHandle pnh("~");
    scan_topic_ = pnh.param<std::string>("scan_topic", "laser/scan");
    frame_ = pnh.param<std::string>("frame", "laser_link");
    beams_ = pnh.param<int>("beams", 360);
    bad_parameter_ = pnh.param<std::string>("bad_parameter", "");
    lcm_log_ = pnh.param<std::string>("lcm_log", "");
    topics_ = std::make_unique<Topics>(*nh_, scan_topic_);
    cmd_vel_ = nh_->advertise<geometry_msgs::Twist>("cmd_vel", 10);
    estop_ = nh_->advertise<std_msgs::Bool>("e_stop", 1, true);
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
    spinner_ = std::make_unique<ros::AsyncSpinner>(2);
    spinner_->start();
  }
  static void TearDownTestSuite() {
    spinner_->stop();
    tf_listener_.reset();
    tf_buffer_.reset();
    topics_.reset();
    cmd_vel_.shutdown();
    estop_.shutdown();
    nh_.reset();
  }

  // Publishes cmd_vel at 20 Hz for `seconds`; returns the wall time of the last one.
  static double drive(double linear, double angular, double seconds) {
    geometry_msgs::Twist t;
    t.linear.x = linear;
    t.angular.z = angular;
    const double end = wallNow() + seconds;
    double last = wallNow();
    while (wallNow() < end) {
      cmd_vel_.publish(t);
      last = wallNow();
      ros::WallDuration(0.05).sleep();
    }
    return last;
  }
  static bool waitForOdom() {
    return waitFor([] { return !topics_->odom().empty(); }, kFirstMessageS);
  }
  // Waits until cmd_vel has a subscriber (the Hw nodelet's).
  static bool waitForCmdVelSubscriber() {
    return waitFor([] { return cmd_vel_.getNumSubscribers() > 0 && estop_.getNumSubscribers() > 0; },
                   kFirstMessageS);
  }

  static std::unique_ptr<ros::NodeHandle> nh_;
  static std::unique_ptr<Topics> topics_;
  static ros::Publisher cmd_vel_, estop_;
  static std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  static std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  static std::unique_ptr<ros::AsyncSpinner> spinner_;
  static std::string scan_topic_, frame_, bad_parameter_, lcm_log_;
  static int beams_;
};

std::unique_ptr<ros::NodeHandle> HwNodeletTest::nh_;
std::unique_ptr<Topics> HwNodeletTest::topics_;
ros::Publisher HwNodeletTest::cmd_vel_, HwNodeletTest::estop_;
std::unique_ptr<tf2_ros::Buffer> HwNodeletTest::tf_buffer_;
std::unique_ptr<tf2_ros::TransformListener> HwNodeletTest::tf_listener_;
std::unique_ptr<ros::AsyncSpinner> HwNodeletTest::spinner_;
std::string HwNodeletTest::scan_topic_, HwNodeletTest::frame_, HwNodeletTest::bad_parameter_,
    HwNodeletTest::lcm_log_;
int HwNodeletTest::beams_ = 360;

// Tests run in the order written (gtest's default), each building on the last.

TEST_F(HwNodeletTest, LaserScansHaveTheMountFrameAndBeams) {
  ASSERT_TRUE(waitFor([] { return topics_->scans().size() >= 3; }, kFirstMessageS))
      << "fewer than 3 scans on " << scan_topic_;
  for (const sensor_msgs::LaserScan& s : topics_->scans()) {
    EXPECT_EQ(s.header.frame_id, frame_);
    ASSERT_EQ(static_cast<int>(s.ranges.size()), beams_);
    // A full circle, counter-clockwise (REP-103).
    EXPECT_NEAR(s.angle_min, -M_PI, 1e-3);
    EXPECT_NEAR(s.angle_increment, 2.0 * M_PI / beams_, 1e-6);
    EXPECT_GT(s.range_max, s.range_min);
    int finite = 0;
    for (float r : s.ranges) {
      if (std::isfinite(r)) {
        ++finite;
        EXPECT_GE(r, s.range_min);
        EXPECT_LE(r, s.range_max);
      } else {
        EXPECT_TRUE(std::isinf(r) && r > 0) << "an empty beam must be +inf";
      }
    }
    // The emulator's room (20 m x 8 m) is within range nearly all round.
    EXPECT_GT(finite, beams_ / 2);
  }
  const auto scans = topics_->scans();
  EXPECT_LT(scans.front().header.stamp, scans.back().header.stamp);
}

TEST_F(HwNodeletTest, OdometryArrivesInTheOdomFrame) {
  ASSERT_TRUE(waitForOdom()) << "no odom";
  nav_msgs::Odometry o;
  ASSERT_TRUE(topics_->lastOdom(o));
  EXPECT_EQ(o.header.frame_id, "odom");
  EXPECT_EQ(o.child_frame_id, "base_link");
  // Standing still before any command.
  EXPECT_LT(std::fabs(o.twist.twist.linear.x), kStoppedSpeed);
  // odom -> base_link -> the LiDAR's frame on tf.
  EXPECT_TRUE(tf_buffer_->canTransform("odom", frame_, ros::Time(0), ros::Duration(5.0)))
      << "no tf odom -> " << frame_;
}

TEST_F(HwNodeletTest, CmdVelMovesTheWheelsAndTheWatchdogStopsThem) {
  ASSERT_TRUE(waitForOdom());
  ASSERT_TRUE(waitForCmdVelSubscriber()) << "nobody subscribes cmd_vel / e_stop";
  std_msgs::Bool release;
  release.data = false;
  estop_.publish(release);
  nav_msgs::Odometry before;
  ASSERT_TRUE(topics_->lastOdom(before));

  const double last_command = drive(0.2, 0.0, 2.5);
  nav_msgs::Odometry moving;
  ASSERT_TRUE(topics_->lastOdom(moving));
  const double dx = moving.pose.pose.position.x - before.pose.pose.position.x;
  EXPECT_GT(dx, 0.15) << "0.2 m/s for 2.5 s (with the 0.5 m/s^2 ramp) should drive ~0.45 m forward";
  const double speed = forwardSpeed(topics_->odom(), last_command - 1.0, last_command);
  EXPECT_GT(speed, 0.12) << "mean speed over the last second of cmd_vel";
  EXPECT_LT(speed, 0.28);

  // No more cmd_vel: the 0.25 s watchdog zeroes the command, the emulated
  // wheels (50 ms lag) stop, and odometry says so: the first sample from which
  // the chair moves less than 5 mm in the next 0.3 s.
  constexpr double kHold = 0.3;
  double stopped_at = -1.0;
  ASSERT_TRUE(waitFor(
      [&] {
        const std::vector<OdomSample> odom = topics_->odom();
        if (odom.empty()) return false;
        for (const OdomSample& s : odom) {
          if (s.received <= last_command) continue;
          if (odom.back().received < s.received + kHold) return false;  // not enough seen yet
          if (travel(odom, s.received, s.received + kHold) < 0.005) {
            stopped_at = s.received;
            return true;
          }
        }
        return false;
      },
      5.0))
      << "odometry still moving 5 s after the last cmd_vel";
  const double delay = stopped_at - last_command;
  ROS_INFO("stopped %.3f s after the last cmd_vel", delay);
  RecordProperty("watchdog_stop_ms", static_cast<int>(std::lround(delay * 1000.0)));
  EXPECT_GT(delay, 0.15) << "stopped before the watchdog could have fired";
  EXPECT_LT(delay, 1.0) << "the watchdog (0.25 s) + wheel lag should stop the chair within ~0.5 s";
  // And it stays stopped: no travel, and the twist says zero once the wheels are still.
  ros::WallDuration(1.0).sleep();
  const std::vector<OdomSample> odom = topics_->odom();
  EXPECT_LT(travel(odom, stopped_at, wallNow()), 0.01);
  for (const OdomSample& s : odom) {
    if (s.received > stopped_at + 0.5) {
      EXPECT_LT(std::fabs(s.linear), kStoppedSpeed) << "twist not zero " << s.received - stopped_at << " s after stopping";
    }
  }
}

TEST_F(HwNodeletTest, EstopLatchesZeroUntilReleased) {
  ASSERT_TRUE(waitForCmdVelSubscriber());
  std_msgs::Bool msg;
  msg.data = true;
  estop_.publish(msg);
  ros::WallDuration(0.3).sleep();
  const double start = wallNow();
  const double end = drive(0.2, 0.0, 1.5);
  EXPECT_LT(travel(topics_->odom(), start, end + 0.2), 0.01) << "moved while the e-stop was on";

  msg.data = false;
  estop_.publish(msg);
  ros::WallDuration(0.3).sleep();
  const double last = drive(0.2, 0.0, 2.0);
  EXPECT_GT(forwardSpeed(topics_->odom(), last - 0.8, last), 0.1) << "not moving again after the e-stop was released";
}

TEST_F(HwNodeletTest, SlamBuildsAMapFromTheScans) {
  nav_msgs::OccupancyGrid map;
  ASSERT_TRUE(waitFor([&] { return topics_->map(map); }, 30.0)) << "no /map from the Slam nodelet";
  EXPECT_EQ(map.header.frame_id, "map");
  EXPECT_GT(map.info.width, 0u);
  EXPECT_GT(map.info.height, 0u);
  int known = 0;
  for (int8_t c : map.data) known += c >= 0;
  EXPECT_GT(known, 100) << "the map has (almost) no known cells";
  EXPECT_TRUE(tf_buffer_->canTransform("map", "odom", ros::Time(0), ros::Duration(10.0))) << "no tf map -> odom";
  EXPECT_TRUE(tf_buffer_->canTransform("map", frame_, ros::Time(0), ros::Duration(5.0)))
      << "no tf chain map -> odom -> base_link -> " << frame_;
}

TEST_F(HwNodeletTest, BadParameterIsReportedByNameAndTheManagerKeepsRunning) {
  if (bad_parameter_.empty()) GTEST_SKIP() << "no ~bad_parameter given";
  const bool reported = waitFor(
      [] {
        for (const std::string& e : topics_->errors()) {
          if (e.find(bad_parameter_) != std::string::npos) return true;
        }
        return false;
      },
      20.0);
  std::string seen;
  for (const std::string& e : topics_->errors()) seen += "\n  " + e;
  EXPECT_TRUE(reported) << "no ERROR naming " << bad_parameter_ << "; errors seen:" << seen;
  // The first Hw nodelet still publishes.
  const std::size_t before = topics_->odom().size();
  EXPECT_TRUE(waitFor([&] { return topics_->odom().size() > before + 10; }, 5.0)) << "odom stopped";
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_hw_nodelet");
  return RUN_ALL_TESTS();
}

// The raw traffic went to the LCM log (the file provider stands in for
// lcm-logger): the LiDAR's serial bytes decode to revolutions again, and the
// CAN frames and motor commands are there.
TEST_F(HwNodeletTest, RawTrafficIsRecordedOnLcm) {
  ASSERT_FALSE(lcm_log_.empty());
  std::map<std::string, int> events;
  std::vector<uint8_t> lidar_rx;
  try {
    wheelchair_hw::LcmLogReader reader(lcm_log_);
    wheelchair_hw::LcmLogEvent e;
    while (reader.next(e)) {
      ++events[e.channel];
      if (e.channel != "HW_SERIAL_laser") continue;
      const wheelchair_hw::LcmSerialChunk chunk = wheelchair_hw::decodeLcmSerialChunk(e.data.data(), e.data.size());
      if (chunk.direction == wheelchair_hw::LcmDirection::kRx) {
        lidar_rx.insert(lidar_rx.end(), chunk.bytes.begin(), chunk.bytes.end());
      }
    }
  } catch (const std::exception& e) {
    // The log is still being written: its last event may be cut short.
    ASSERT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  EXPECT_GT(events["HW_SERIAL_laser"], 10);
  EXPECT_GT(events["HW_CAN_base"], 10);
  EXPECT_GT(events["HW_MOTOR_CMD"], 10);
  // The emulator's A2M8 streams express capsules in auto mode; let the decoder find the descriptor.
  int revolutions = 0;
  for (const auto format : {wheelchair_hw::RplidarFormat::kStandard, wheelchair_hw::RplidarFormat::kExpress,
                            wheelchair_hw::RplidarFormat::kDense, wheelchair_hw::RplidarFormat::kUltra}) {
    wheelchair_hw::RplidarDecoder decoder;
    decoder.reset(format);
    std::vector<wheelchair_hw::RplidarRevolution> out;
    decoder.feed(lidar_rx.data(), lidar_rx.size(), 0.0, out);
    revolutions = std::max(revolutions, static_cast<int>(out.size()));
  }
  EXPECT_GT(revolutions, 5);
}

// The replay backend re-runs the recorded serial bytes through the same
// decoder: a second Hw, loaded now into the same manager under another LiDAR
// name, plays the log the first one is writing (up to where it is written),
// paced by its stamps, and publishes scans of the same room in its own frame.
TEST_F(HwNodeletTest, ReplayBackendPublishesTheRecordedScans) {
  std::mutex mutex;
  std::vector<sensor_msgs::LaserScan> scans;
  ros::Subscriber sub = nh_->subscribe<sensor_msgs::LaserScan>(
      "replayed/scan", 100, [&](const sensor_msgs::LaserScan::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        scans.push_back(*m);
      });
  const std::string manager = ros::NodeHandle("~").param<std::string>("manager", "manager");
  nh_->setParam("/hw_replay/lidars", std::vector<std::string>{"replayed"});
  nh_->setParam("/hw_replay/replayed/backend", std::string("replay"));
  nh_->setParam("/hw_replay/replayed/log", lcm_log_);
  nh_->setParam("/hw_replay/replayed/channel", std::string("HW_SERIAL_laser"));
  nh_->setParam("/hw_replay/replayed/realtime", true);
  nh_->setParam("/hw_replay/lcm_url", std::string(""));
  nh_->setParam("/hw_replay/base/backend", std::string("none"));
  nodelet::NodeletLoad load;
  load.request.name = "/hw_replay";
  load.request.type = "wheelchair_hw/Hw";
  ASSERT_TRUE(ros::service::waitForService("/" + manager + "/load_nodelet", ros::Duration(10.0)));
  ASSERT_TRUE(ros::service::call("/" + manager + "/load_nodelet", load) && load.response.success);
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return scans.size() >= 5;
      },
      30.0))
      << "fewer than 5 scans replayed";
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& scan : scans) {
    EXPECT_EQ(scan.header.frame_id, "replayed_link");
    EXPECT_EQ(scan.ranges.size(), static_cast<size_t>(beams_));
    int finite = 0;
    for (float r : scan.ranges) finite += std::isfinite(r);
    EXPECT_GT(finite, beams_ / 2);
  }
  // Moved to now, keeping the recorded spacing (10 Hz).
  const double spacing = (scans[4].header.stamp - scans[0].header.stamp).toSec() / 4.0;
  EXPECT_NEAR(spacing, 0.1, 0.05);
  EXPECT_NEAR((ros::Time::now() - scans.front().header.stamp).toSec(), 0.0, 30.0);
}

// The base's replay backend: the CAN frames of the same log through the same
// signal map and odometry re-run the recorded drive; a
// third Hw publishes it on replayed/odom (no tf, so it does not fight the live one).
TEST_F(HwNodeletTest, ReplayBaseBackendReRunsTheRecordedDrive) {
  std::mutex mutex;
  std::vector<nav_msgs::Odometry> replayed;
  ros::Subscriber sub = nh_->subscribe<nav_msgs::Odometry>(
      "replayed/odom", 100000, [&](const nav_msgs::Odometry::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        replayed.push_back(*m);
      });
  const std::vector<OdomSample> live = topics_->odom();
  ASSERT_FALSE(live.empty());
  double live_max_x = 0.0;
  for (const OdomSample& s : live) live_max_x = std::max(live_max_x, s.x);
  ASSERT_GT(live_max_x, 0.1) << "the live chair did not drive in the tests before";

  std::string signals;
  ASSERT_TRUE(nh_->getParam("/hw/base/signals", signals));
  const std::string manager = ros::NodeHandle("~").param<std::string>("manager", "manager");
  nh_->setParam("/hw_base_replay/lidars", std::vector<std::string>{});
  nh_->setParam("/hw_base_replay/lcm_url", std::string(""));
  nh_->setParam("/hw_base_replay/publish_tf", false);
  nh_->setParam("/hw_base_replay/base/backend", std::string("replay"));
  nh_->setParam("/hw_base_replay/base/log", lcm_log_);
  // Paced (4 x), so that the subscription is up before the recorded drive plays.
  nh_->setParam("/hw_base_replay/base/realtime", true);
  nh_->setParam("/hw_base_replay/base/speed", 4.0);
  nh_->setParam("/hw_base_replay/base/signals", signals);
  nodelet::NodeletLoad load;
  load.request.name = "/hw_base_replay";
  load.request.type = "wheelchair_hw/Hw";
  load.request.remap_source_args = {"/odom", "/cmd_vel", "/e_stop"};
  load.request.remap_target_args = {"/replayed/odom", "/replayed/cmd_vel", "/replayed/e_stop"};
  ASSERT_TRUE(ros::service::call("/" + manager + "/load_nodelet", load) && load.response.success);
  // Done when nothing new comes for a second.
  std::size_t seen = 0;
  double quiet_since = wallNow();
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        if (replayed.size() != seen) {
          seen = replayed.size();
          quiet_since = wallNow();
        }
        return seen > 100 && wallNow() - quiet_since > 1.0;
      },
      30.0))
      << "the base replay published " << seen << " odometry messages";
  std::lock_guard<std::mutex> lock(mutex);
  double replay_max_x = 0.0;
  for (const nav_msgs::Odometry& o : replayed) {
    EXPECT_EQ(o.header.frame_id, "odom");
    replay_max_x = std::max(replay_max_x, o.pose.pose.position.x);
  }
  // The same encoder counts through the same odometry: the same furthest point.
  EXPECT_NEAR(replay_max_x, live_max_x, 0.01);
}
