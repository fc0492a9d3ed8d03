// The LaserMerger nodelet: N LaserScan topics in, one virtual LaserScan in
// the output frame out (as ira_laser_tools' laserscan_multi_merger), never
// waiting for a silent input. The geometry is ScanMerger's (ROS-free); this
// file reads parameters, looks up tf and converts.
//
// Parameters (private):
//   ~input_topics    list of sensor_msgs/LaserScan topics (required)
//   ~output_topic    the merged scan (default scan)
//   ~output_frame    the virtual sensor's frame, fixed to every LiDAR (default base_link)
//   ~odom_frame      for motion compensation, odom -> output_frame at each
//                    stamp (default odom; "" or no such tf: none)
//   ~angle_min, ~angle_max, ~angle_increment   rad (default -pi, pi, pi/360)
//   ~range_min, ~range_max   m, from the output frame's origin (default 0, 30)
//   ~max_age         s; an input's latest scan older than this is left out (default 0.5)
//   ~unseen_bins     inf | nan: bins no input looked into (default inf)
//   ~rate            Hz; 0 (default): a merged scan on every input scan
//   ~tf_timeout      s to wait for a tf at a scan's stamp (default 0.1)
// The merged scan is stamped with the newest input's stamp.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ros_parameters.h"
#include "slam_plugins/scan_merger.h"
#include "wheelchair_hw/ros_conversions.h"

namespace slam_plugins {

using wheelchair_hw::Pose2D;

namespace {
std::string stripSlash(const std::string& frame) { return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame; }
}  // namespace

class LaserMergerNodelet : public nodelet::Nodelet {
 private:
  void onInit() override;
  void configure();
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg, std::size_t input);
  void onTimer(const ros::TimerEvent&);
  bool mountOf(const std::string& frame, wheelchair_hw::SensorMount& mount);
  std::optional<Pose2D> odometryAt(const ros::Time& stamp);
  void publish();

  std::vector<std::string> input_topics_;
  std::string output_topic_ = "scan";
  std::string output_frame_ = "base_link";
  std::string odom_frame_ = "odom";
  double rate_ = 0.0;
  double tf_timeout_ = 0.1;
  std::unique_ptr<ScanMerger> merger_;

  std::mutex mutex_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::vector<ros::Subscriber> subs_;
  ros::Publisher pub_;
  ros::Timer timer_;
  std::map<std::string, wheelchair_hw::SensorMount> mounts_;  // by frame, looked up once
  std::vector<double> last_input_stamp_;
  bool odometry_seen_ = false;
  double last_published_ = -1.0;
};

void LaserMergerNodelet::configure() {
  const RosParameters params(getPrivateNodeHandle());
  for (const std::string& name :
       params.unknown({"input_topics", "output_topic", "output_frame", "odom_frame", "angle_min", "angle_max",
                       "angle_increment", "range_min", "range_max", "max_age", "unseen_bins", "rate", "tf_timeout"})) {
    NODELET_WARN("LaserMerger: unknown parameter %s (ignored)", name.c_str());
  }
  if (!params.has("input_topics")) params.fail("input_topics", "missing: give the LaserScan topics to merge");
  input_topics_ = params.names("input_topics", {});
  output_topic_ = params.text("output_topic", output_topic_);
  if (output_topic_.empty()) params.fail("output_topic", "must not be empty");
  output_frame_ = stripSlash(params.text("output_frame", output_frame_));
  if (output_frame_.empty()) params.fail("output_frame", "must not be empty");
  odom_frame_ = stripSlash(params.text("odom_frame", odom_frame_));
  rate_ = params.number("rate", rate_);
  if (rate_ < 0.0) params.fail("rate", "must be >= 0 Hz (0: on every input scan)");
  tf_timeout_ = params.number("tf_timeout", tf_timeout_);
  if (tf_timeout_ < 0.0) params.fail("tf_timeout", "must be >= 0 s");

  ScanMerger::Options o;
  o.name = output_frame_;
  o.angle_min = params.number("angle_min", o.angle_min);
  o.angle_max = params.number("angle_max", o.angle_max);
  o.angle_increment = params.number("angle_increment", o.angle_increment);
  o.range_min = params.number("range_min", o.range_min);
  o.range_max = params.number("range_max", o.range_max);
  o.max_age = params.number("max_age", o.max_age);
  const std::string unseen = params.text("unseen_bins", "inf");
  if (unseen == "inf") {
    o.unseen_bins = ScanMerger::UnseenBins::kInfinity;
  } else if (unseen == "nan") {
    o.unseen_bins = ScanMerger::UnseenBins::kNaN;
  } else {
    params.fail("unseen_bins", "must be inf or nan, got '" + unseen + "'");
  }
  try {
    merger_ = std::make_unique<ScanMerger>(o, input_topics_.size());
  } catch (const std::invalid_argument& e) {
    // "ScanMerger: <option> <what>": the options are the parameters of the same names.
    std::string what = e.what();
    const std::string prefix = "ScanMerger: ";
    if (what.compare(0, prefix.size(), prefix) == 0) what = what.substr(prefix.size());
    const std::size_t space = what.find(' ');
    const std::string option = what.substr(0, space);
    params.fail(option == "inputs" ? "input_topics" : option, space == std::string::npos ? what : what.substr(space + 1));
  }
  last_input_stamp_.assign(input_topics_.size(), -1.0);
}

void LaserMergerNodelet::onInit() {
  try {
    configure();
  } catch (const std::exception& e) {
    NODELET_FATAL("LaserMerger: %s", e.what());
    merger_.reset();
    return;
  }
  ros::NodeHandle& nh = getNodeHandle();
  tf_buffer_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(10.0));
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh, true);
  pub_ = nh.advertise<sensor_msgs::LaserScan>(output_topic_, 10);
  for (std::size_t i = 0; i < input_topics_.size(); ++i) {
    subs_.push_back(nh.subscribe<sensor_msgs::LaserScan>(
        input_topics_[i], 10, [this, i](const sensor_msgs::LaserScan::ConstPtr& msg) { onScan(msg, i); }));
  }
  if (rate_ > 0.0) timer_ = nh.createTimer(ros::Duration(1.0 / rate_), &LaserMergerNodelet::onTimer, this);
  std::string topics;
  for (const std::string& t : input_topics_) topics += (topics.empty() ? "" : ", ") + nh.resolveName(t);
  NODELET_INFO("LaserMerger: %s -> %s (%zu bins in %s, %s)", topics.c_str(), nh.resolveName(output_topic_).c_str(),
               merger_->beams(), output_frame_.c_str(),
               rate_ > 0.0 ? ("at " + std::to_string(rate_) + " Hz").c_str() : "on every input scan");
}

bool LaserMergerNodelet::mountOf(const std::string& frame, wheelchair_hw::SensorMount& mount) {
  const auto it = mounts_.find(frame);
  if (it != mounts_.end()) {
    mount = it->second;
    return true;
  }
  geometry_msgs::TransformStamped t;
  try {
    t = tf_buffer_->lookupTransform(output_frame_, frame, ros::Time(0), ros::Duration(tf_timeout_));
  } catch (const tf2::TransformException& e) {
    NODELET_WARN_THROTTLE(5.0, "LaserMerger: no transform %s -> %s yet (%s); scans dropped", output_frame_.c_str(),
                          frame.c_str(), e.what());
    return false;
  }
  mount = wheelchair_hw::mountFromTransformMsg(t.transform, frame);
  mounts_[frame] = mount;
  return true;
}

std::optional<Pose2D> LaserMergerNodelet::odometryAt(const ros::Time& stamp) {
  if (odom_frame_.empty()) return std::nullopt;
  try {
    // Wait only once odometry is known to exist: without it every scan would wait in vain.
    const ros::Duration wait = odometry_seen_ ? ros::Duration(tf_timeout_) : ros::Duration(0);
    const geometry_msgs::TransformStamped t = tf_buffer_->lookupTransform(odom_frame_, output_frame_, stamp, wait);
    odometry_seen_ = true;
    return wheelchair_hw::fromTransformMsg(t.transform);
  } catch (const tf2::TransformException& e) {
    if (odometry_seen_) {
      NODELET_WARN_THROTTLE(5.0, "LaserMerger: no odometry at %.3f s (%s): merging without motion compensation",
                            stamp.toSec(), e.what());
    }
    return std::nullopt;
  }
}

void LaserMergerNodelet::onScan(const sensor_msgs::LaserScan::ConstPtr& msg, std::size_t input) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!merger_) return;
  const double stamp = msg->header.stamp.toSec();
  if (stamp < last_input_stamp_[input]) {
    NODELET_WARN_THROTTLE(5.0, "LaserMerger: %s went back in time (%.3f s after %.3f s): scan dropped",
                          input_topics_[input].c_str(), stamp, last_input_stamp_[input]);
    return;
  }
  wheelchair_hw::SensorMount mount;
  if (!mountOf(stripSlash(msg->header.frame_id), mount)) return;
  try {
    merger_->setScan(input, wheelchair_hw::fromLaserScan(*msg, mount), odometryAt(msg->header.stamp));
  } catch (const std::exception& e) {
    NODELET_WARN_THROTTLE(5.0, "LaserMerger: scan on %s not used: %s", input_topics_[input].c_str(), e.what());
    return;
  }
  last_input_stamp_[input] = stamp;
  if (rate_ == 0.0) publish();
}

void LaserMergerNodelet::onTimer(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!merger_) return;
  // Nothing new since the last merge: nothing to publish.
  if (merger_->newestStamp() > last_published_) publish();
}

void LaserMergerNodelet::publish() {
  ScanMerger::Summary summary;
  const wheelchair_hw::Scan merged = merger_->mergeLatest(&summary);
  if (summary.inputs_used == 0 || !std::isfinite(merged.stamp) || merged.stamp <= 0.0) return;
  auto msg = boost::make_shared<sensor_msgs::LaserScan>();
  wheelchair_hw::toLaserScan(merged, wheelchair_hw::toRosTime(merged.stamp), *msg);
  msg->header.frame_id = output_frame_;
  last_published_ = merged.stamp;
  if (summary.stale_inputs > 0 || summary.missing_inputs > 0) {
    NODELET_WARN_THROTTLE(10.0, "LaserMerger: merging %zu of %zu inputs (%zu stale, %zu never heard from)",
                          summary.inputs_used, merger_->inputs(), summary.stale_inputs, summary.missing_inputs);
  }
  pub_.publish(msg);
}

}  // namespace slam_plugins

PLUGINLIB_EXPORT_CLASS(slam_plugins::LaserMergerNodelet, nodelet::Nodelet)
