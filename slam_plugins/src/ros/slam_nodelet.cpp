// The Slam nodelet: any SlamBackend (pluginlib) behind ROS topics and tf.
// All of SLAM is in the backend; this file reads parameters, converts
// messages, looks up tf and publishes.
//
// Parameters (private):
//   ~plugin, ~linear_update, ~angular_update, ~max_range, ~min_range,
//   ~resolution, ~particles, ~threads, ~use_odometry, ~seed, ~<plugin>/...
//                    the SLAM configuration (SlamConfig: the same keys as a
//                    slam YAML; `rosparam load` such a file into ~)
//   ~scan_topics     list of sensor_msgs/LaserScan topics (default [scan]): one
//                    per LiDAR (native multi-LiDAR) or the LaserMerger's output
//   ~map_frame, ~odom_frame, ~base_frame   (map, odom, base_link)
//   ~publish_tf      publish map -> odom (default true)
//   ~transform_tolerance   s the map -> odom tf is future-dated by (default 0.1)
//   ~transform_publish_period  s between map -> odom re-publications while no
//                    scan comes (default 0.05; 0: only with each scan)
//   ~map_update_interval  s between /map publications (default 5)
//   ~tf_timeout      s to wait for odom -> base_link at a scan's stamp (default 0.2)
//   ~map_file        base path for ~save_map (default slam_map: in the manager's
//                    working directory); writes <base>.yaml/.pgm and <base>.wcmap
//   ~save_on_shutdown  save to ~map_file when the nodelet stops (default false)
//   ~initial_map     a map to publish on /map at start: map_server YAML or .wcmap
//                    (default: none); the backend still maps from scratch
// Subscribes the scan topics and tf; publishes tf map -> odom, map and
// map_metadata (latched), ~pose (geometry_msgs/PoseStamped, each scan),
// ~path (nav_msgs/Path, the revised trajectory, with each map); service
// ~save_map (std_srvs/Trigger).
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <pluginlib/class_loader.hpp>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "ros_parameters.h"
#include "slam_plugins/native_map_file.h"
#include "slam_plugins/slam_backend.h"
#include "slam_plugins/slam_config.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/map_file.h"
#include "wheelchair_hw/ros_conversions.h"

namespace slam_plugins {

using wheelchair_hw::ConfigError;
using wheelchair_hw::Pose2D;

namespace {
const std::string kPluginPrefix = "slam_plugins/";

std::string stripSlash(const std::string& frame) { return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame; }

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The sensor name of a frame: "front_link" -> "front" (SensorMount::frameId's inverse).
std::string sensorName(const std::string& frame) {
  return endsWith(frame, "_link") && frame.size() > 5 ? frame.substr(0, frame.size() - 5) : frame;
}
}  // namespace

class SlamNodelet : public nodelet::Nodelet {
 public:
  ~SlamNodelet() override;

 private:
  void onInit() override;
  void configure();
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg);
  bool mountOf(const std::string& frame, wheelchair_hw::SensorMount& mount);
  void publishTransform(const ros::Time& stamp);
  void onTransformTimer(const ros::TimerEvent&);
  void onMapTimer(const ros::TimerEvent&);
  void publishMap(const wheelchair_hw::OccupancyGrid& grid, const ros::Time& stamp);
  void publishPath(const std::vector<wheelchair_hw::StampedPose>& poses, const ros::Time& stamp);
  bool onSaveMap(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  // Writes <base>.yaml, <base>.pgm and <base>.wcmap; returns what it wrote.
  std::string save(const std::string& base);

  // Configuration.
  SlamConfig config_;
  std::vector<std::string> scan_topics_;
  std::string map_frame_ = "map", odom_frame_ = "odom", base_frame_ = "base_link";
  bool publish_tf_ = true;
  double transform_tolerance_ = 0.1;
  double transform_publish_period_ = 0.05;
  double map_update_interval_ = 5.0;
  double tf_timeout_ = 0.2;
  std::string map_file_ = "slam_map";
  bool save_on_shutdown_ = false;
  std::string initial_map_;

  // The loader must outlive the backend it made.
  std::unique_ptr<pluginlib::ClassLoader<SlamBackend>> loader_;
  boost::shared_ptr<SlamBackend> backend_;
  std::mutex mutex_;  // the backend and the state below

  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_broadcaster_;
  std::vector<ros::Subscriber> scan_subs_;
  ros::Publisher map_pub_, metadata_pub_, pose_pub_, path_pub_;
  ros::ServiceServer save_service_;
  ros::Timer transform_timer_, map_timer_;

  std::map<std::string, wheelchair_hw::SensorMount> mounts_;  // by frame, looked up once
  bool have_pose_ = false;
  bool map_dirty_ = false;
  double last_stamp_ = -1.0;
  ros::Time last_tf_stamp_;
  ros::Time last_scan_stamp_;
  uint64_t dropped_no_odometry_ = 0, dropped_no_mount_ = 0, dropped_out_of_order_ = 0, dropped_bad_ = 0;
};

SlamNodelet::~SlamNodelet() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (backend_ && save_on_shutdown_ && have_pose_) {
    try {
      const std::string what = save(map_file_);
      ROS_INFO("Slam: saved on shutdown: %s", what.c_str());
    } catch (const std::exception& e) {
      ROS_ERROR("Slam: saving on shutdown failed: %s", e.what());
    }
  }
  backend_.reset();
}

void SlamNodelet::configure() {
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  const RosParameters params(pnh);
  static const std::set<std::string> kOwn = {"scan_topics", "map_frame", "odom_frame", "base_frame", "publish_tf",
                                             "transform_tolerance", "transform_publish_period", "map_update_interval",
                                             "tf_timeout", "map_file", "save_on_shutdown", "initial_map"};
  scan_topics_ = params.names("scan_topics", {"scan"});
  map_frame_ = params.text("map_frame", map_frame_);
  odom_frame_ = params.text("odom_frame", odom_frame_);
  base_frame_ = params.text("base_frame", base_frame_);
  for (const char* key : {"map_frame", "odom_frame", "base_frame"}) {
    if (params.text(key, "x").empty()) params.fail(key, "must not be empty");
  }
  publish_tf_ = params.boolean("publish_tf", publish_tf_);
  transform_tolerance_ = params.number("transform_tolerance", transform_tolerance_);
  if (transform_tolerance_ < 0.0) params.fail("transform_tolerance", "must be >= 0 s");
  transform_publish_period_ = params.number("transform_publish_period", transform_publish_period_);
  if (transform_publish_period_ < 0.0) params.fail("transform_publish_period", "must be >= 0 s (0: with each scan only)");
  map_update_interval_ = params.number("map_update_interval", map_update_interval_);
  if (!(map_update_interval_ > 0.0)) params.fail("map_update_interval", "must be > 0 s");
  tf_timeout_ = params.number("tf_timeout", tf_timeout_);
  if (tf_timeout_ < 0.0) params.fail("tf_timeout", "must be >= 0 s");
  map_file_ = params.text("map_file", map_file_);
  if (map_file_.empty()) params.fail("map_file", "must not be empty");
  save_on_shutdown_ = params.boolean("save_on_shutdown", save_on_shutdown_);
  initial_map_ = params.text("initial_map", "");

  // Everything else is the SLAM configuration; unknown keys fail there.
  try {
    config_ = SlamConfig::parse(params.yaml(kOwn), params.source());
  } catch (const ConfigError& e) {
    // Say that the nodelet's own parameters are allowed too.
    const std::string what = e.what(), prefix = e.key() + ": ";
    const std::size_t at = what.find(prefix);
    if (what.find("unknown key") == std::string::npos || at == std::string::npos) throw;
    std::string own;
    for (const std::string& k : kOwn) own += (own.empty() ? "" : ", ") + k;
    throw ConfigError(e.file(), e.key(), what.substr(at + prefix.size()) + "; or one of the nodelet's: " + own);
  }
  loader_ = std::make_unique<pluginlib::ClassLoader<SlamBackend>>("slam_plugins", "slam_plugins::SlamBackend");
  const std::string lookup = kPluginPrefix + config_.plugin;
  if (!loader_->isClassAvailable(lookup)) {
    params.fail("plugin", "backend '" + config_.plugin + "' is not exported as a pluginlib plugin");
  }
  backend_ = loader_->createInstance(lookup);
  backend_->configure(config_);
}

void SlamNodelet::onInit() {
  try {
    configure();
  } catch (const std::exception& e) {
    // No throw: the manager stays up and nothing restarts this nodelet in a loop.
    NODELET_FATAL("Slam: %s", e.what());
    backend_.reset();
    return;
  }
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();

  // Every callback of this nodelet runs on its single-threaded queue; tf
  // arrives on the listener's own thread, so waiting for it here is fine.
  tf_buffer_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(30.0));
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh, true);
  if (publish_tf_) tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();

  map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  metadata_pub_ = nh.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
  pose_pub_ = pnh.advertise<geometry_msgs::PoseStamped>("pose", 10);
  path_pub_ = pnh.advertise<nav_msgs::Path>("path", 1, true);
  save_service_ = pnh.advertiseService("save_map", &SlamNodelet::onSaveMap, this);

  if (!initial_map_.empty()) {
    try {
      NativeMap initial;
      if (endsWith(initial_map_, NativeMapFile::kExtension)) {
        initial = NativeMapFile::load(initial_map_);
      } else {
        initial.grid = wheelchair_hw::MapFile::load(initial_map_);
      }
      const ros::Time now = ros::Time::now();
      publishMap(initial.grid, now);
      if (!initial.trajectory.empty()) publishPath(initial.trajectory, now);
      NODELET_INFO("Slam: published the initial map %s (%d x %d cells)", initial_map_.c_str(), initial.grid.width(),
                   initial.grid.height());
    } catch (const std::exception& e) {
      NODELET_FATAL("Slam: ~initial_map: %s", e.what());
      backend_.reset();
      return;
    }
  }

  for (const std::string& topic : scan_topics_) {
    scan_subs_.push_back(nh.subscribe(topic, 20, &SlamNodelet::onScan, this));
  }
  if (publish_tf_ && transform_publish_period_ > 0.0) {
    transform_timer_ = nh.createTimer(ros::Duration(transform_publish_period_), &SlamNodelet::onTransformTimer, this);
  }
  map_timer_ = nh.createTimer(ros::Duration(map_update_interval_), &SlamNodelet::onMapTimer, this);

  std::string topics;
  for (const std::string& t : scan_topics_) topics += (topics.empty() ? "" : ", ") + nh.resolveName(t);
  NODELET_INFO("Slam: backend %s on %s; frames %s -> %s -> %s", config_.plugin.c_str(), topics.c_str(),
               map_frame_.c_str(), odom_frame_.c_str(), base_frame_.c_str());
}

bool SlamNodelet::mountOf(const std::string& frame, wheelchair_hw::SensorMount& mount) {
  const auto it = mounts_.find(frame);
  if (it != mounts_.end()) {
    mount = it->second;
    return true;
  }
  geometry_msgs::TransformStamped t;
  try {
    // A fixed mount: the latest transform, once.
    t = tf_buffer_->lookupTransform(base_frame_, frame, ros::Time(0), ros::Duration(tf_timeout_));
  } catch (const tf2::TransformException& e) {
    NODELET_WARN_THROTTLE(5.0, "Slam: no mount for frame '%s' yet (%s); scans dropped", frame.c_str(), e.what());
    return false;
  }
  mount = wheelchair_hw::mountFromTransformMsg(t.transform, sensorName(frame));
  mount.noise_std = 0.0;
  mounts_[frame] = mount;
  NODELET_INFO("Slam: sensor '%s' (frame %s) at (%.3f, %.3f, yaw %.3f) in %s", mount.name.c_str(), frame.c_str(),
               mount.x, mount.y, mount.yaw, base_frame_.c_str());
  return true;
}

void SlamNodelet::onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!backend_) return;
  const std::string frame = stripSlash(msg->header.frame_id);
  const double stamp = msg->header.stamp.toSec();
  if (stamp < last_stamp_) {
    // The backend takes scans in time order only (of all sensors together).
    ++dropped_out_of_order_;
    NODELET_WARN_THROTTLE(5.0, "Slam: scan in %s at %.3f s is older than the last one (%.3f s): dropped (%lu so far)",
                          frame.c_str(), stamp, last_stamp_, static_cast<unsigned long>(dropped_out_of_order_));
    return;
  }
  wheelchair_hw::SensorMount mount;
  if (!mountOf(frame, mount)) {
    ++dropped_no_mount_;
    return;
  }
  Pose2D odometry;
  try {
    const geometry_msgs::TransformStamped t =
        tf_buffer_->lookupTransform(odom_frame_, base_frame_, msg->header.stamp, ros::Duration(tf_timeout_));
    odometry = wheelchair_hw::fromTransformMsg(t.transform);
  } catch (const tf2::TransformException& e) {
    ++dropped_no_odometry_;
    NODELET_WARN_THROTTLE(5.0, "Slam: no odometry %s -> %s at %.3f s (%s): scan dropped (%lu so far)",
                          odom_frame_.c_str(), base_frame_.c_str(), stamp, e.what(),
                          static_cast<unsigned long>(dropped_no_odometry_));
    return;
  }
  try {
    const wheelchair_hw::Scan scan = wheelchair_hw::fromLaserScan(*msg, mount);
    if (backend_->addScan(scan, odometry)) map_dirty_ = true;
  } catch (const std::exception& e) {
    ++dropped_bad_;
    NODELET_WARN_THROTTLE(5.0, "Slam: scan in %s at %.3f s not used: %s", frame.c_str(), stamp, e.what());
    return;
  }
  last_stamp_ = stamp;
  last_scan_stamp_ = msg->header.stamp;
  have_pose_ = true;
  publishTransform(msg->header.stamp + ros::Duration(transform_tolerance_));
  pose_pub_.publish(boost::make_shared<geometry_msgs::PoseStamped>(
      wheelchair_hw::toPoseStamped(backend_->pose(), msg->header.stamp, map_frame_)));
}

void SlamNodelet::publishTransform(const ros::Time& stamp) {
  // Stamps only move forward: a listener sees no repeated or older data.
  if (!tf_broadcaster_ || !have_pose_ || stamp <= last_tf_stamp_) return;
  last_tf_stamp_ = stamp;
  tf_broadcaster_->sendTransform(wheelchair_hw::toTransformStamped(backend_->mapToOdom(), stamp, map_frame_, odom_frame_));
}

void SlamNodelet::onTransformTimer(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!backend_) return;
  publishTransform(ros::Time::now() + ros::Duration(transform_tolerance_));
}

void SlamNodelet::publishMap(const wheelchair_hw::OccupancyGrid& grid, const ros::Time& stamp) {
  auto msg = boost::make_shared<nav_msgs::OccupancyGrid>(wheelchair_hw::toOccupancyGridMsg(grid, stamp, map_frame_));
  metadata_pub_.publish(boost::make_shared<nav_msgs::MapMetaData>(msg->info));
  map_pub_.publish(msg);
}

void SlamNodelet::publishPath(const std::vector<wheelchair_hw::StampedPose>& poses, const ros::Time& stamp) {
  path_pub_.publish(boost::make_shared<nav_msgs::Path>(wheelchair_hw::toPath(poses, stamp, map_frame_)));
}

void SlamNodelet::onMapTimer(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!backend_ || !map_dirty_) return;
  map_dirty_ = false;
  try {
    const wheelchair_hw::OccupancyGrid grid = backend_->map();
    if (grid.width() > 0 && grid.height() > 0) publishMap(grid, last_scan_stamp_);
    publishPath(backend_->trajectory(), last_scan_stamp_);
  } catch (const std::exception& e) {
    NODELET_ERROR_THROTTLE(5.0, "Slam: map update failed: %s", e.what());
  }
  const CostSummary c = backend_->cost();
  NODELET_DEBUG("Slam: %lu scans, %lu integrated, %lu rejected, last update %.1f ms, max %.1f ms, %.1f MB",
                static_cast<unsigned long>(c.scans), static_cast<unsigned long>(c.integrations),
                static_cast<unsigned long>(c.rejected_scans), 1e3 * c.last_update_s, 1e3 * c.max_update_s,
                c.memory_bytes / 1048576.0);
}

std::string SlamNodelet::save(const std::string& base) {
  NativeMap native;
  native.grid = backend_->map();
  if (native.grid.width() <= 0 || native.grid.height() <= 0) throw std::runtime_error("the map is still empty");
  native.trajectory = backend_->trajectory();
  native.backend = backend_->name();
  wheelchair_hw::MapFile::save(native.grid, base);
  const std::string native_path = base + NativeMapFile::kExtension;
  NativeMapFile::save(native_path, native);
  return base + ".yaml, " + base + ".pgm, " + native_path + " (" + std::to_string(native.grid.width()) + " x " +
         std::to_string(native.grid.height()) + " cells, " + std::to_string(native.trajectory.size()) + " poses)";
}

bool SlamNodelet::onSaveMap(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!backend_) {
    res.success = false;
    res.message = "the Slam nodelet is not configured (see its FATAL message)";
    return true;
  }
  try {
    res.message = "wrote " + save(map_file_);
    res.success = true;
    NODELET_INFO("Slam: %s", res.message.c_str());
  } catch (const std::exception& e) {
    res.success = false;
    res.message = std::string("saving to ") + map_file_ + " failed: " + e.what();
    NODELET_ERROR("Slam: %s", res.message.c_str());
  }
  return true;
}

}  // namespace slam_plugins

PLUGINLIB_EXPORT_CLASS(slam_plugins::SlamNodelet, nodelet::Nodelet)
