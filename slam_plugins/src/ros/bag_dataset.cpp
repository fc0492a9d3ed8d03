#include "slam_plugins/bag_dataset.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/ros_conversions.h"

namespace slam_plugins {

using wheelchair_hw::ConfigError;
using wheelchair_hw::Pose2D;
using wheelchair_hw::StampedPose;

namespace {
struct Link {
  std::string parent;
  Pose2D pose;
  double z = 0.0;
};

std::string stripSlash(const std::string& frame) { return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame; }

double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

// The pose of `frame` in `base` through the static links; false if not connected.
bool chain(const std::map<std::string, Link>& links, const std::string& base, std::string frame, Pose2D& pose,
           double& z) {
  pose = Pose2D();
  z = 0.0;
  for (int depth = 0; depth < 32; ++depth) {
    if (frame == base) return true;
    const auto it = links.find(frame);
    if (it == links.end()) return false;
    pose = it->second.pose * pose;
    z += it->second.z;
    frame = it->second.parent;
  }
  return false;
}

// Odometry at t by linear interpolation between the samples around it.
bool interpolate(const std::vector<StampedPose>& track, double t, double max_gap, Pose2D& out) {
  if (track.empty()) return false;
  auto it = std::lower_bound(track.begin(), track.end(), t,
                             [](const StampedPose& p, double stamp) { return p.stamp < stamp; });
  if (it == track.end()) {
    if (t - track.back().stamp > max_gap) return false;
    out = track.back().pose;
    return true;
  }
  if (it == track.begin()) {
    if (it->stamp - t > max_gap) return false;
    out = it->pose;
    return true;
  }
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  if (b.stamp - a.stamp > max_gap) return false;
  const double s = b.stamp > a.stamp ? (t - a.stamp) / (b.stamp - a.stamp) : 0.0;
  out = {a.pose.x + s * (b.pose.x - a.pose.x), a.pose.y + s * (b.pose.y - a.pose.y),
         wheelchair_hw::normalizeAngle(a.pose.theta + s * wheelchair_hw::normalizeAngle(b.pose.theta - a.pose.theta))};
  return true;
}

void sortTrack(std::vector<StampedPose>& track) {
  std::stable_sort(track.begin(), track.end(), [](const StampedPose& a, const StampedPose& b) { return a.stamp < b.stamp; });
}
}  // namespace

Dataset BagDataset::load(const std::string& path, const Options& options) {
  Dataset data;
  data.name = path.substr(path.find_last_of('/') + 1);
  if (data.name.size() > 4 && data.name.compare(data.name.size() - 4, 4, ".bag") == 0) data.name.resize(data.name.size() - 4);

  std::map<std::string, Link> links;  // child -> static link
  std::vector<StampedPose> tf_odometry, topic_odometry;
  struct RawScan {
    std::string topic;
    sensor_msgs::LaserScan::ConstPtr msg;
  };
  std::vector<RawScan> raw;
  try {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Read);
    rosbag::View view(bag);
    std::set<std::string> wanted(options.scan_topics.begin(), options.scan_topics.end());
    for (const rosbag::MessageInstance& m : view) {
      const std::string& topic = m.getTopic();
      if (m.isType<tf2_msgs::TFMessage>()) {
        const auto tf = m.instantiate<tf2_msgs::TFMessage>();
        for (const auto& t : tf->transforms) {
          const std::string parent = stripSlash(t.header.frame_id), child = stripSlash(t.child_frame_id);
          const Pose2D p{t.transform.translation.x, t.transform.translation.y, yawOf(t.transform.rotation)};
          if (parent == options.odom_frame && child == options.base_frame) {
            tf_odometry.push_back({t.header.stamp.toSec(), p});
          } else if (!links.count(child)) {
            links[child] = {parent, p, t.transform.translation.z};  // first seen: fixed mounts
          }
        }
      } else if (m.isType<sensor_msgs::LaserScan>()) {
        if (!wanted.empty() && !wanted.count(topic)) continue;
        raw.push_back({topic, m.instantiate<sensor_msgs::LaserScan>()});
      } else if (m.isType<nav_msgs::Odometry>()) {
        const auto odom = m.instantiate<nav_msgs::Odometry>();
        const StampedPose p{odom->header.stamp.toSec(),
                            {odom->pose.pose.position.x, odom->pose.pose.position.y, yawOf(odom->pose.pose.orientation)}};
        if (topic == options.ground_truth_topic) {
          data.ground_truth.push_back(p);
        } else if (topic == options.odom_topic) {
          topic_odometry.push_back(p);
        }
      }
    }
    bag.close();
  } catch (const rosbag::BagException& e) {
    throw ConfigError(path, "", std::string("unreadable bag: ") + e.what());
  } catch (const ros::Exception& e) {
    throw ConfigError(path, "", std::string("unreadable bag: ") + e.what());
  }
  if (raw.empty()) throw ConfigError(path, "", "no sensor_msgs/LaserScan messages in the bag");

  std::vector<StampedPose>& track = tf_odometry.empty() ? topic_odometry : tf_odometry;
  if (track.empty()) {
    throw ConfigError(path, "", "no odometry: neither tf " + options.odom_frame + " -> " + options.base_frame +
                                    " nor nav_msgs/Odometry on " + options.odom_topic);
  }
  data.notes.push_back(std::string("odometry from ") + (tf_odometry.empty() ? options.odom_topic : "tf " +
                       options.odom_frame + " -> " + options.base_frame));
  sortTrack(track);
  sortTrack(data.ground_truth);
  data.odometry_track = track;

  std::map<std::string, double> last_stamp;
  std::map<std::string, std::size_t> skipped_counts;
  auto skip = [&](const std::string& why) {
    ++data.skipped_scans;
    ++skipped_counts[why];
  };
  struct Converted {
    wheelchair_hw::Scan scan;
    Pose2D odometry;
  };
  std::vector<Converted> scans;
  for (const RawScan& r : raw) {
    const sensor_msgs::LaserScan& msg = *r.msg;
    const double stamp = msg.header.stamp.toSec();
    const std::string frame = stripSlash(msg.header.frame_id);
    if (!(msg.angle_increment != 0.0f) || !std::isfinite(msg.angle_increment) || !std::isfinite(msg.angle_min)) {
      skip("bad angles");
      continue;
    }
    const double expected = std::round((msg.angle_max - msg.angle_min) / msg.angle_increment) + 1.0;
    if (msg.ranges.empty() || std::fabs(expected - static_cast<double>(msg.ranges.size())) > 1.0) {
      skip("range count does not match the angles");
      continue;
    }
    auto last = last_stamp.find(r.topic);
    if (last != last_stamp.end() && stamp < last->second) {
      skip("stamp goes backwards");
      continue;
    }
    last_stamp[r.topic] = stamp;
    Converted c;
    if (!interpolate(track, stamp, options.max_odometry_gap, c.odometry)) {
      skip("no odometry near its stamp");
      continue;
    }
    wheelchair_hw::SensorMount mount;
    Pose2D in_base;
    double z = 0.0;
    if (!chain(links, options.base_frame, frame, in_base, z)) {
      skip("no transform " + options.base_frame + " -> " + frame);
      continue;
    }
    const std::string suffix = "_link";
    mount.name = frame.size() > suffix.size() && frame.compare(frame.size() - suffix.size(), suffix.size(), suffix) == 0
                     ? frame.substr(0, frame.size() - suffix.size())
                     : frame;
    mount.x = in_base.x;
    mount.y = in_base.y;
    mount.z = z;
    mount.yaw = in_base.theta;
    mount.min_range = std::max(0.0f, msg.range_min);
    mount.max_range = msg.range_max > msg.range_min ? msg.range_max : std::numeric_limits<float>::max();
    mount.beams = static_cast<int>(msg.ranges.size());
    mount.fov = std::fabs(msg.angle_max - msg.angle_min);
    mount.noise_std = 0.0;
    if (msg.scan_time > 0.0f) mount.rate_hz = 1.0 / msg.scan_time;
    c.scan.stamp = stamp;
    c.scan.mount = mount;
    c.scan.scan_time = msg.scan_time;
    c.scan.ranges.assign(msg.ranges.begin(), msg.ranges.end());
    c.scan.angle_min = msg.angle_min;
    c.scan.angle_increment = msg.angle_increment;
    if (msg.angle_increment < 0.0f) {  // clockwise: store counter-clockwise
      std::reverse(c.scan.ranges.begin(), c.scan.ranges.end());
      c.scan.angle_min = msg.angle_min + (msg.ranges.size() - 1) * msg.angle_increment;
      c.scan.angle_increment = -msg.angle_increment;
    }
    for (float& v : c.scan.ranges) {
      if (v >= msg.range_max) v = std::numeric_limits<float>::infinity();  // "no return" readings
    }
    scans.push_back(std::move(c));
  }
  std::stable_sort(scans.begin(), scans.end(),
                   [](const Converted& a, const Converted& b) { return a.scan.stamp < b.scan.stamp; });
  for (Converted& c : scans) {
    data.scans.push_back(std::move(c.scan));
    data.odometry.push_back(c.odometry);
  }
  for (const auto& kv : skipped_counts) {
    data.notes.push_back("skipped " + std::to_string(kv.second) + " scans: " + kv.first);
  }
  if (data.scans.empty()) throw ConfigError(path, "", "no usable scans (" + data.notes.back() + ")");
  return data;
}

}  // namespace slam_plugins
