// The Sim nodelet: the lockstep Simulation behind ROS topics, paced to the
// wall clock (or not). All the simulation is in the ROS-free core; this file
// reads parameters, converts messages and keeps time.
//
// Parameters (private):
//   ~world          world name or file (default small_room)
//   ~sensors        sensor YAML (default "": the default sensor)
//   ~model          chair model YAML (default "": the default chair)
//   ~seed           non-negative integer (default 1)
//   ~noise          thesis | probabilistic | none (default thesis)
//   ~start          [x, y, yaw] (default: the circuit's, else the world's start)
//   ~rate_factor    1 = real time, N = N x real time, 0 = as fast as possible (default 1)
//   ~circuit        circuit name or YAML; set: the nodelet drives it; empty (default): follow cmd_vel
//   ~cmd_vel_timeout  simulated seconds after the last cmd_vel before the chair stops (default 0.5)
//   ~publish_clock  publish /clock (default true); stamps start at 1000 s of sim time
// Publishes /clock, <sensor>/scan (frame <sensor>_link), odom (odom -> base_link),
// ground_truth (map -> base_link, never in tf), tf odom -> base_link and the
// static base_link -> <sensor>_link; subscribes cmd_vel (geometry_msgs/Twist).
#include <geometry_msgs/Twist.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/ros_conversions.h"
#include "wheelchair_sim/simulation_setup.h"

namespace wheelchair_sim {

using wheelchair_hw::ConfigError;

namespace {
// Simulated time 0 is this ROS time, so that no stamp is ever ros::Time(0).
constexpr double kEpoch = 1000.0;
// Running this far behind the wall clock, the pacer gives up catching up.
constexpr double kMaxLagS = 0.5;

// Typed reads of private parameters; a wrong type names the parameter.
class Parameters {
 public:
  explicit Parameters(const ros::NodeHandle& nh) : nh_(nh) {}

  bool has(const std::string& key) const { return nh_.hasParam(key); }

  std::string text(const std::string& key, const std::string& fallback) const {
    XmlRpc::XmlRpcValue v;
    if (!get(key, v)) return fallback;
    if (v.getType() != XmlRpc::XmlRpcValue::TypeString) fail(key, "expected a string");
    return static_cast<std::string>(v);
  }

  double number(const std::string& key, double fallback) const {
    XmlRpc::XmlRpcValue v;
    if (!get(key, v)) return fallback;
    const double d = toNumber(key, v);
    return d;
  }

  bool boolean(const std::string& key, bool fallback) const {
    XmlRpc::XmlRpcValue v;
    if (!get(key, v)) return fallback;
    if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean) fail(key, "expected true or false");
    return static_cast<bool>(v);
  }

  uint64_t seed(const std::string& key, uint64_t fallback) const {
    XmlRpc::XmlRpcValue v;
    if (!get(key, v)) return fallback;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) {
      const int i = static_cast<int>(v);
      if (i < 0) fail(key, "must be a non-negative integer");
      return static_cast<uint64_t>(i);
    }
    if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {  // seeds beyond 32 bits
      const std::string s = static_cast<std::string>(v);
      if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) {
        fail(key, "must be a non-negative integer, got '" + s + "'");
      }
      try {
        return std::stoull(s);
      } catch (const std::exception&) {
        fail(key, "'" + s + "' is out of range");
      }
    }
    fail(key, "must be a non-negative integer");
  }

  // [x, y, yaw]; false when absent.
  bool pose(const std::string& key, wheelchair_hw::Pose2D& out) const {
    XmlRpc::XmlRpcValue v;
    if (!get(key, v)) return false;
    if (v.getType() != XmlRpc::XmlRpcValue::TypeArray || v.size() != 3) fail(key, "expected [x, y, yaw]");
    out = {toNumber(key, v[0]), toNumber(key, v[1]), toNumber(key, v[2])};
    return true;
  }

  // Private parameters this nodelet does not know.
  std::vector<std::string> unknown(const std::set<std::string>& known) const {
    std::vector<std::string> names, out;
    if (!nh_.getParamNames(names)) return out;
    const std::string prefix = nh_.getNamespace() + "/";
    for (const std::string& n : names) {
      if (n.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string rest = n.substr(prefix.size());
      const std::string first = rest.substr(0, rest.find('/'));
      if (!known.count(first)) out.push_back("~" + rest);
    }
    return out;
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ConfigError("ROS parameters of " + nh_.getNamespace(), "~" + key, what);
  }

 private:
  bool get(const std::string& key, XmlRpc::XmlRpcValue& v) const { return nh_.hasParam(key) && nh_.getParam(key, v); }

  double toNumber(const std::string& key, XmlRpc::XmlRpcValue& v) const {
    double d;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) {
      d = static_cast<int>(v);
    } else if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
      d = static_cast<double>(v);
    } else {
      fail(key, "expected a number");
    }
    if (!std::isfinite(d)) fail(key, "must be finite");
    return d;
  }

  ros::NodeHandle nh_;
};
}  // namespace

class SimNodelet : public nodelet::Nodelet {
 public:
  ~SimNodelet() override { stop(); }

 private:
  void onInit() override;
  void run();
  void stop();
  void publishClock(const ros::Time& t);
  void publishState(const ros::Time& t);
  void onCmdVel(const geometry_msgs::Twist::ConstPtr& msg);
  ros::Time stamp(double sim_time) const { return wheelchair_hw::toRosTime(epoch_ + sim_time); }

  std::unique_ptr<SimulationSetup> setup_;
  double rate_factor_ = 1.0;
  double cmd_vel_timeout_ = 0.5;
  bool publish_clock_ = true;
  double epoch_ = kEpoch;

  ros::Publisher clock_pub_, odom_pub_, ground_truth_pub_;
  std::vector<ros::Publisher> scan_pubs_;
  ros::Subscriber cmd_vel_sub_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> static_tf_;

  // The latest cmd_vel and the simulated time it arrived at.
  std::mutex cmd_mutex_;
  wheelchair_hw::VelocityCommand cmd_;
  double cmd_time_ = -1e9;
  std::atomic<double> sim_time_{0.0};

  std::thread thread_;
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  bool stopping_ = false;
};

void SimNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  try {
    const Parameters params(pnh);
    for (const std::string& name : params.unknown({"world", "sensors", "model", "seed", "noise", "start", "rate_factor",
                                                   "circuit", "cmd_vel_timeout", "publish_clock"})) {
      NODELET_WARN("Sim: unknown parameter %s (ignored)", name.c_str());
    }
    SimulationSetup::Options o;
    o.key_prefix = "~";
    o.world = params.text("world", "small_room");
    o.sensors = params.text("sensors", "");
    o.model = params.text("model", "");
    o.circuit = params.text("circuit", "");
    o.noise = params.text("noise", "thesis");
    o.seed = params.seed("seed", 1);
    o.has_start = params.pose("start", o.start);
    rate_factor_ = params.number("rate_factor", 1.0);
    if (rate_factor_ < 0.0) params.fail("rate_factor", "must be >= 0 (0: as fast as possible)");
    cmd_vel_timeout_ = params.number("cmd_vel_timeout", 0.5);
    if (!(cmd_vel_timeout_ > 0.0)) params.fail("cmd_vel_timeout", "must be > 0 s");
    publish_clock_ = params.boolean("publish_clock", true);
    setup_ = std::make_unique<SimulationSetup>(o);
  } catch (const std::exception& e) {
    // No throw: the manager stays up and nothing restarts this nodelet in a loop.
    NODELET_FATAL("Sim: %s", e.what());
    setup_.reset();
    return;
  }

  if (publish_clock_) clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  for (const wheelchair_hw::SensorMount& m : setup_->sensors()) {
    scan_pubs_.push_back(nh.advertise<sensor_msgs::LaserScan>(m.name + "/scan", 10));
  }
  odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 50);
  ground_truth_pub_ = nh.advertise<nav_msgs::Odometry>("ground_truth", 50);
  tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();
  static_tf_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
  if (setup_->circuit()) {
    NODELET_INFO("Sim: driving circuit '%s'; cmd_vel is ignored", setup_->circuit()->name().c_str());
  } else {
    cmd_vel_sub_ = nh.subscribe("cmd_vel", 10, &SimNodelet::onCmdVel, this);
  }
  const wheelchair_hw::Pose2D& s = setup_->start();
  NODELET_INFO("Sim: world %s, %zu sensor(s), start (%.3f, %.3f, %.3f) from the %s, rate factor %g%s",
               setup_->worldFile().c_str(), setup_->sensors().size(), s.x, s.y, s.theta,
               setup_->startSource().c_str(), rate_factor_, rate_factor_ == 0.0 ? " (as fast as possible)" : "");
  thread_ = std::thread(&SimNodelet::run, this);
}

void SimNodelet::stop() {
  {
    std::lock_guard<std::mutex> lock(stop_mutex_);
    stopping_ = true;
  }
  stop_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void SimNodelet::onCmdVel(const geometry_msgs::Twist::ConstPtr& msg) {
  if (!std::isfinite(msg->linear.x) || !std::isfinite(msg->angular.z)) {
    // A NaN or infinite command stops the chair rather than being clamped to full speed.
    NODELET_WARN_THROTTLE(1.0, "cmd_vel with a non-finite velocity (%g, %g): stopping", msg->linear.x,
                          msg->angular.z);
    std::lock_guard<std::mutex> lock(cmd_mutex_);
    cmd_ = {};
    cmd_time_ = sim_time_.load();
    return;
  }
  std::lock_guard<std::mutex> lock(cmd_mutex_);
  cmd_.linear = msg->linear.x;
  cmd_.angular = msg->angular.z;
  cmd_time_ = sim_time_.load();
}

void SimNodelet::publishClock(const ros::Time& t) {
  if (!publish_clock_) return;
  auto clock = boost::make_shared<rosgraph_msgs::Clock>();
  clock->clock = t;
  clock_pub_.publish(clock);
}

void SimNodelet::publishState(const ros::Time& t) {
  const Simulation& sim = setup_->simulation();
  odom_pub_.publish(boost::make_shared<nav_msgs::Odometry>(
      wheelchair_hw::toOdometry(sim.odometry(), sim.odometryVelocity(), t, "odom", "base_link")));
  tf_->sendTransform(wheelchair_hw::toTransformStamped(sim.odometry(), t, "odom", "base_link"));
  ground_truth_pub_.publish(boost::make_shared<nav_msgs::Odometry>(
      wheelchair_hw::toOdometry(sim.groundTruth(), sim.velocity(), t, "map", "base_link")));
}

void SimNodelet::run() {
  try {
    Simulation& sim = setup_->simulation();
    Circuit* circuit = setup_->circuit();
    if (!publish_clock_) {
      // Someone else keeps time (or none does): start the simulation now.
      const ros::Time now = ros::Time::now();
      if (!now.isZero()) epoch_ = now.toSec();
    }
    std::vector<geometry_msgs::TransformStamped> statics;
    for (const auto& m : sim.sensors()) statics.push_back(wheelchair_hw::mountTransform(m, stamp(0.0)));
    for (const auto& w : wheelchair_hw::wheelTransforms(sim.model().wheel_separation, sim.model().wheel_diameter,
                                                        stamp(0.0))) {
      statics.push_back(w);
    }
    static_tf_->sendTransform(statics);
    publishClock(stamp(0.0));
    publishState(stamp(0.0));

    const double tick = sim.options().tick;
    auto anchor_wall = std::chrono::steady_clock::now();
    uint64_t anchor_ticks = sim.ticks();
    bool circuit_done = false;
    while (ros::ok()) {
      wheelchair_hw::VelocityCommand command;
      if (circuit && !circuit_done) {
        if (circuit->finished() || sim.time() >= circuit->timeLimit()) {
          circuit_done = true;
          NODELET_INFO("Sim: circuit '%s' %s at %.2f s of sim time; the chair now stands still",
                       circuit->name().c_str(), circuit->finished() ? "finished" : "timed out", sim.time());
        } else {
          command = circuit->command(sim.time(), sim.groundTruth());
        }
      } else if (!circuit) {
        std::lock_guard<std::mutex> lock(cmd_mutex_);
        if (sim.time() - cmd_time_ <= cmd_vel_timeout_) command = cmd_;
      }

      sim.step(command);
      sim_time_.store(sim.time());
      const ros::Time t = stamp(sim.time());
      publishClock(t);  // time first, so that listeners never see a message from their future
      for (const wheelchair_hw::Scan& scan : sim.scans()) {
        for (std::size_t i = 0; i < sim.sensors().size(); ++i) {
          if (sim.sensors()[i].name != scan.mount.name) continue;
          auto msg = boost::make_shared<sensor_msgs::LaserScan>();
          wheelchair_hw::toLaserScan(scan, stamp(scan.stamp), *msg);
          scan_pubs_[i].publish(msg);
        }
      }
      publishState(t);

      std::unique_lock<std::mutex> lock(stop_mutex_);
      if (rate_factor_ > 0.0) {
        const auto target = anchor_wall + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                              std::chrono::duration<double>((sim.ticks() - anchor_ticks) * tick / rate_factor_));
        const auto now = std::chrono::steady_clock::now();
        if (now - target > std::chrono::duration<double>(kMaxLagS)) {
          NODELET_WARN_THROTTLE(5.0, "Sim: cannot keep up with %g x real time; running as fast as possible",
                                rate_factor_);
          anchor_wall = now;
          anchor_ticks = sim.ticks();
        }
        stop_cv_.wait_until(lock, target, [this] { return stopping_; });
      }
      if (stopping_) break;
    }
  } catch (const std::exception& e) {
    NODELET_FATAL("Sim: stopped: %s", e.what());
  }
}

}  // namespace wheelchair_sim

PLUGINLIB_EXPORT_CLASS(wheelchair_sim::SimNodelet, nodelet::Nodelet)
