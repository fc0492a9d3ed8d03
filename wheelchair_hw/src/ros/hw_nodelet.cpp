// The Hw nodelet: the real chair's drivers behind ROS topics. Backends are
// chosen by parameters (hw_config.h lists them all); the drivers, odometry and
// motor commander are the ROS-free core, this file moves their data.
//
// Backends:  rplidar | replay | sim per LiDAR, can | replay | sim | none for the
//            base; sim is a DriverBackend plugin (wheelchair_sim/SimBackend) that
//            puts the base and every sim LiDAR in one simulated world.
// Publishes  <name>/scan (sensor_msgs/LaserScan, frame <name>_link) per LiDAR,
//            odom (nav_msgs/Odometry) and tf odom -> base_link from the encoders,
//            the static base_link -> <name>_link mounts.
// Subscribes cmd_vel (geometry_msgs/Twist) -> MotorCommander -> BaseDriver::write
//            at ~base/command_rate; no cmd_vel for ~base/watchdog_timeout: zero;
//            e_stop (std_msgs/Bool): true latches zero until false.
// Threads:   one per LiDAR (open with backoff, then revolution after revolution)
//            and one for the base (encoder reads between the command ticks, so the
//            BaseDriver is only ever used from one thread).
// Time:      stamps are ROS time (wall time on the chair, and for the sim backend,
//            which runs in real time; replays are moved to now). Faster than real
//            time on /clock is wheelchair_sim/Sim's job, which publishes these topics.
// A bad parameter is reported (NODELET_ERROR naming it) and the nodelet stays
// idle; the manager and the other nodelets keep running.
#include <geometry_msgs/Twist.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <pluginlib/class_loader.hpp>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Bool.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hw_config.h"
#include "hw_parameters.h"
#include "wheelchair_hw/can_base_driver.h"
#include "wheelchair_hw/driver_backend.h"
#include "wheelchair_hw/lcm_can_transport.h"
#include "wheelchair_hw/lcm_traffic.h"
#include "wheelchair_hw/replay_base_driver.h"
#include "wheelchair_hw/replay_lidar_driver.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/ros_conversions.h"
#include "wheelchair_hw/signal_map.h"

namespace wheelchair_hw {

namespace {
constexpr double kBackoffMinS = 0.2;
constexpr double kBackoffMaxS = 5.0;
constexpr double kRevolutionWaitS = 0.2;

double rosNow() { return ros::Time::now().toSec(); }
}  // namespace

class HwNodelet : public nodelet::Nodelet {
 public:
  ~HwNodelet() override { shutdown(); }

 private:
  struct Lidar {
    HwLidarConfig config;
    std::unique_ptr<LidarDriver> driver;
    std::function<std::string()> last_error;  // the driver's reason, when it says
    std::function<bool()> finished;           // a replay that has played its log
    ros::Publisher pub;
    std::thread thread;
  };

  void onInit() override;
  void makeBackend();
  void makeLidar(Lidar& lidar, std::size_t index);
  void makeBase();
  void lidarLoop(Lidar& lidar);
  void baseLoop();
  void publishOdometry(const ros::Time& stamp);
  void onCmdVel(const geometry_msgs::Twist::ConstPtr& msg);
  void onEstop(const std_msgs::Bool::ConstPtr& msg);
  // Sleeps up to `seconds`; false when the nodelet is shutting down.
  bool pause(double seconds);
  bool quitting() const { return quit_.load(); }
  void shutdown();

  HwConfig config_;
  // Before the drivers, so that they go first: a plugin's drivers run its library's code.
  std::unique_ptr<pluginlib::ClassLoader<DriverBackend>> backend_loader_;
  pluginlib::UniquePtr<DriverBackend> backend_;
  std::vector<std::unique_ptr<Lidar>> lidars_;

  std::unique_ptr<LcmTraffic> traffic_;  // the raw traffic on LCM, for lcm-logger and replay
  std::unique_ptr<BaseDriver> base_;
  std::function<std::string()> base_error_;  // the driver's reason, when it says
  std::function<bool()> base_finished_;      // a replay that has played its log
  std::string base_description_ = "none";
  std::unique_ptr<DiffDriveOdometry> odometry_;
  std::unique_ptr<MotorCommander> commander_;
  std::thread base_thread_;
  ros::Publisher odom_pub_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> static_tf_;

  std::atomic<bool> quit_{false};
  std::mutex quit_mutex_;
  std::condition_variable quit_cv_;

  // Last, so that they go first: no callback runs on a half-destroyed nodelet.
  ros::Subscriber cmd_vel_sub_, estop_sub_;
};

void HwNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  try {
    config_ = HwConfig::load(HwParameters(pnh));
    LcmTraffic::Options lcm;
    lcm.provider_url = config_.lcm_url;
    traffic_ = std::make_unique<LcmTraffic>(lcm);
    if (!config_.lcm_url.empty() && !traffic_->ok()) NODELET_WARN("Hw: no LCM traffic: %s", traffic_->error().c_str());
    if (config_.usesSim()) makeBackend();
    for (std::size_t i = 0; i < config_.lidars.size(); ++i) {
      auto lidar = std::make_unique<Lidar>();
      lidar->config = config_.lidars[i];
      makeLidar(*lidar, i);
      lidars_.push_back(std::move(lidar));
    }
    if (config_.base.backend != "none") makeBase();
  } catch (const std::exception& e) {
    // No throw: the manager stays up and nothing restarts this nodelet in a loop.
    NODELET_ERROR("Hw: %s", e.what());
    lidars_.clear();
    base_.reset();
    backend_.reset();
    return;
  }
  for (const std::string& w : config_.warnings) NODELET_WARN("Hw: %s", w.c_str());
  if (config_.lidars.empty()) NODELET_WARN("Hw: ~lidars is empty: no LaserScan is published");

  tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();
  static_tf_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
  std::vector<geometry_msgs::TransformStamped> mounts;
  for (auto& l : lidars_) {
    l->pub = nh.advertise<sensor_msgs::LaserScan>(l->config.name + "/scan", 10);
    mounts.push_back(mountTransform(l->config.mount, ros::Time::now(), config_.base_frame));
  }
  if (base_) {
    for (const auto& w : wheelTransforms(config_.base.odometry.wheel_separation, config_.base.odometry.wheel_diameter,
                                         ros::Time::now(), config_.base_frame)) {
      mounts.push_back(w);
    }
  }
  if (!mounts.empty()) static_tf_->sendTransform(mounts);

  if (base_) {
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 50);
    cmd_vel_sub_ = nh.subscribe("cmd_vel", 10, &HwNodelet::onCmdVel, this, ros::TransportHints().tcpNoDelay());
    estop_sub_ = nh.subscribe("e_stop", 10, &HwNodelet::onEstop, this, ros::TransportHints().tcpNoDelay());
    base_thread_ = std::thread(&HwNodelet::baseLoop, this);
  } else {
    NODELET_WARN("Hw: ~base/backend is none: no odometry, cmd_vel is not followed");
  }
  for (auto& l : lidars_) l->thread = std::thread(&HwNodelet::lidarLoop, this, std::ref(*l));
  NODELET_INFO("Hw: %zu LiDAR(s), base: %s", lidars_.size(), base_description_.c_str());
}

void HwNodelet::makeBackend() {
  // The sim LiDARs' mounts, in the order of their indices below.
  DriverBackend::Settings s;
  s.parameters = config_.sim_parameters;
  s.parameter_source = "ROS parameters of " + getPrivateNodeHandle().getNamespace();
  s.parameter_prefix = "~sim/";
  s.model = config_.model_file;
  for (const HwLidarConfig& l : config_.lidars) {
    if (l.backend == "sim") s.mounts.push_back(l.mount);
  }
  s.ticks_per_revolution = config_.base.odometry.ticks_per_revolution;
  s.clock = rosNow;
  try {
    backend_loader_ = std::make_unique<pluginlib::ClassLoader<DriverBackend>>("wheelchair_hw", "wheelchair_hw::DriverBackend");
    backend_ = backend_loader_->createUniqueInstance(config_.sim_plugin);
  } catch (const pluginlib::PluginlibException& e) {
    throw ConfigError(s.parameter_source, "~sim/plugin", "cannot load driver backend '" + config_.sim_plugin + "': " + e.what());
  }
  backend_->configure(s);
}

void HwNodelet::makeLidar(Lidar& lidar, std::size_t index) {
  const HwLidarConfig& c = lidar.config;
  if (c.backend == "sim") {
    std::size_t sim_index = 0;  // among the sim LiDARs
    for (std::size_t i = 0; i < index; ++i) sim_index += config_.lidars[i].backend == "sim" ? 1 : 0;
    lidar.driver = backend_->makeLidar(sim_index);
    lidar.last_error = [] { return std::string("simulated"); };
    return;
  }
  if (c.backend == "rplidar") {
    RplidarDriver::Options o = c.rplidar;
    o.clock = rosNow;
    LcmTraffic* traffic = traffic_.get();
    const std::string name = c.name;
    o.traffic = [traffic, name](bool transmit, const uint8_t* data, size_t size, double stamp) {
      traffic->publishSerial(name, stamp, transmit ? LcmDirection::kTx : LcmDirection::kRx, data, size);
    };
    auto driver = std::make_unique<RplidarDriver>(o);
    RplidarDriver* raw = driver.get();
    lidar.last_error = [raw] { return raw->lastError(); };
    lidar.driver = std::move(driver);
    return;
  }
  auto driver = std::make_unique<ReplayLidarDriver>(c.replay);
  ReplayLidarDriver* raw = driver.get();
  lidar.last_error = [raw] { return raw->lastError(); };
  lidar.finished = [raw] { return raw->finished(); };
  lidar.driver = std::move(driver);
}

void HwNodelet::makeBase() {
  const HwBaseConfig& c = config_.base;
  if (c.backend == "sim") {
    base_ = backend_->makeBase();
    base_error_ = [] { return std::string("simulated"); };
    base_description_ = "simulated (" + config_.sim_plugin + ")";
  } else if (c.backend == "replay") {
    auto driver = std::make_unique<ReplayBaseDriver>(SignalMap::load(c.signals), c.replay);
    ReplayBaseDriver* raw = driver.get();
    base_error_ = [raw] { return raw->lastError(); };
    base_finished_ = [raw] { return raw->finished(); };
    base_ = std::move(driver);
    base_description_ = "replay of " + c.replay.log_path + " (" + c.replay.channel + ")";
  } else {
    SignalMap map = SignalMap::load(c.signals);  // ConfigError names the file and key
    std::unique_ptr<CanTransport> transport;
    if (c.transport == "slcan") {
      SlcanTransport::Options o = c.slcan;
      o.clock = rosNow;
      transport = std::make_unique<SlcanTransport>(o);
      base_description_ = "CAN over SLCAN on " + c.slcan.device;
    } else {
      SocketCanTransport::Options o = c.socketcan;
      o.clock = rosNow;
      transport = std::make_unique<SocketCanTransport>(o);
      base_description_ = "SocketCAN " + c.socketcan.interface;
    }
    transport = std::make_unique<LcmCanTransport>(std::move(transport), *traffic_, "base", rosNow);
    CanBaseDriver::Options o;
    o.clock = rosNow;
    auto driver = std::make_unique<CanBaseDriver>(std::move(transport), std::move(map), o);
    CanBaseDriver* raw = driver.get();
    base_error_ = [raw] {
      return raw->lastError().empty() ? std::string(raw->transport().isOpen() ? "bus busy or off" : "bus closed")
                                      : raw->lastError();
    };
    base_ = std::move(driver);
  }
  odometry_ = std::make_unique<DiffDriveOdometry>(c.odometry);
  commander_ = std::make_unique<MotorCommander>(c.commander);
}

bool HwNodelet::pause(double seconds) {
  std::unique_lock<std::mutex> lock(quit_mutex_);
  quit_cv_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return quitting(); });
  return !quitting();
}

void HwNodelet::lidarLoop(Lidar& l) {
  const std::string& name = l.config.name;
  double backoff = kBackoffMinS;
  while (!quitting()) {
    if (!l.driver->open() || !l.driver->start()) {
      NODELET_WARN_THROTTLE(5.0, "Hw: LiDAR %s: not started (%s); retrying", name.c_str(), l.last_error().c_str());
      if (!pause(backoff)) break;
      backoff = std::min(2.0 * backoff, kBackoffMaxS);
      continue;
    }
    backoff = kBackoffMinS;
    const LidarInfo info = l.driver->info();
    NODELET_INFO("Hw: LiDAR %s: %s (firmware %s, serial %s) scanning", name.c_str(), info.model.c_str(),
                 info.firmware.c_str(), info.serial_number.c_str());
    bool first = true;
    bool shifted = false;
    double shift = 0.0;  // a replay's recorded stamps, moved to now
    Scan scan;
    while (!quitting()) {
      if (!l.driver->nextRevolution(scan, kRevolutionWaitS)) {
        if (l.finished && l.finished()) break;  // the replay is over
        continue;  // the driver reconnects by itself
      }
      if (l.finished) {
        if (!shifted) shift = rosNow() - scan.stamp;
        shifted = true;
        scan.stamp += shift;
      }
      auto msg = boost::make_shared<sensor_msgs::LaserScan>();
      try {
        toLaserScan(scan, toRosTime(scan.stamp), *msg);
      } catch (const std::exception& e) {
        NODELET_WARN_THROTTLE(5.0, "Hw: LiDAR %s: scan dropped: %s", name.c_str(), e.what());
        continue;
      }
      l.pub.publish(msg);
      if (first) {
        NODELET_INFO("Hw: LiDAR %s: first scan, %zu beams in %s", name.c_str(), msg->ranges.size(),
                     msg->header.frame_id.c_str());
        first = false;
      }
    }
    l.driver->stop();
    if (l.finished && l.finished()) {
      NODELET_INFO("Hw: LiDAR %s: the replay reached the end of its log (%s)", name.c_str(),
                   l.last_error().empty() ? "no error" : l.last_error().c_str());
      return;
    }
  }
}

void HwNodelet::publishOdometry(const ros::Time& stamp) {
  const Pose2D& pose = odometry_->pose();
  const VelocityCommand velocity{odometry_->linearVelocity(), odometry_->angularVelocity()};
  odom_pub_.publish(boost::make_shared<nav_msgs::Odometry>(
      toOdometry(pose, velocity, stamp, config_.odom_frame, config_.base_frame)));
  if (config_.publish_tf) tf_->sendTransform(toTransformStamped(pose, stamp, config_.odom_frame, config_.base_frame));
}

void HwNodelet::baseLoop() {
  double backoff = kBackoffMinS;
  while (!quitting() && !base_->open()) {
    NODELET_WARN_THROTTLE(5.0, "Hw: base: not opened (%s); retrying", base_error_().c_str());
    if (!pause(backoff)) return;
    backoff = std::min(2.0 * backoff, kBackoffMaxS);
  }
  if (quitting()) return;
  NODELET_INFO("Hw: base: open; commands at %g Hz, watchdog %g s", config_.base.command_rate_hz,
               config_.base.commander.watchdog_timeout_s);
  const double period = 1.0 / config_.base.command_rate_hz;
  double next_command = steadySeconds();
  bool first = true;
  bool shifted = false;
  double shift = 0.0;  // a replay's recorded stamps, moved to now
  while (!quitting()) {
    // Encoder frames until the next command is due (at least a millisecond, so
    // that queued frames are taken even when late).
    const double wait = std::max(0.001, next_command - steadySeconds());
    WheelState state;
    const bool got = base_->read(state, wait);
    if (!got && base_finished_ && base_finished_()) {
      const std::string why = base_error_();
      NODELET_INFO("Hw: base: the replay reached the end of its log (%s)", why.empty() ? "no error" : why.c_str());
      break;
    }
    if (got && base_finished_) {
      if (!shifted) shift = rosNow() - state.stamp;
      shifted = true;
      state.stamp += shift;
    }
    if (got && odometry_->update(state)) {
      try {
        publishOdometry(toRosTime(state.stamp));
        if (first) NODELET_INFO("Hw: base: first odometry");
        first = false;
      } catch (const std::exception& e) {
        NODELET_WARN_THROTTLE(5.0, "Hw: base: odometry dropped: %s", e.what());
      }
    }
    const double now = steadySeconds();
    if (now >= next_command) {
      const WheelCommand command = commander_->update();
      traffic_->publishMotorCommand(rosNow(), command);
      if (!base_->write(command)) {
        NODELET_WARN_THROTTLE(5.0, "Hw: base: wheel command not sent (%s)", base_error_().c_str());
      }
      next_command += period;
      if (next_command < now) next_command = now + period;  // fell behind: no burst
    }
  }
  base_->write(WheelCommand());  // leave the wheels stopped
  base_->close();
}

void HwNodelet::onCmdVel(const geometry_msgs::Twist::ConstPtr& msg) {
  // Non-finite values count as zero in the commander.
  commander_->command({msg->linear.x, msg->angular.z});
}

void HwNodelet::onEstop(const std_msgs::Bool::ConstPtr& msg) {
  if (msg->data && !commander_->estopped()) {
    commander_->estop();
    NODELET_WARN("Hw: e-stop: wheels held at zero until e_stop is false");
  } else if (!msg->data && commander_->estopped()) {
    commander_->release();
    NODELET_INFO("Hw: e-stop released");
  }
}

void HwNodelet::shutdown() {
  cmd_vel_sub_.shutdown();
  estop_sub_.shutdown();
  {
    std::lock_guard<std::mutex> lock(quit_mutex_);
    quit_ = true;
  }
  quit_cv_.notify_all();
  for (auto& l : lidars_) {
    if (l->thread.joinable()) l->thread.join();
  }
  if (base_thread_.joinable()) base_thread_.join();
}

}  // namespace wheelchair_hw

PLUGINLIB_EXPORT_CLASS(wheelchair_hw::HwNodelet, nodelet::Nodelet)
