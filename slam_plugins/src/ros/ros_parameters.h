#pragma once

// Typed reads of a nodelet's private ROS parameters for the Slam and
// LaserMerger nodelets; every error is a wheelchair_hw::ConfigError naming
// the node's namespace and the parameter ("~key").

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "wheelchair_hw/config_error.h"

namespace slam_plugins {

class RosParameters {
 public:
  explicit RosParameters(const ros::NodeHandle& nh) : nh_(nh) {}

  bool has(const std::string& key) const { return nh_.hasParam(key); }
  std::string text(const std::string& key, const std::string& fallback) const;
  double number(const std::string& key, double fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  // A list of strings, or one string of names separated by spaces or commas.
  std::vector<std::string> names(const std::string& key, const std::vector<std::string>& fallback) const;

  // The private parameters as one YAML map (what SlamConfig::parse reads),
  // without the keys in `skip`.
  YAML::Node yaml(const std::set<std::string>& skip) const;
  // Private parameters (their first path element) not in `known`, as "~name".
  std::vector<std::string> unknown(const std::set<std::string>& known) const;

  // How errors name where the parameters come from: "ROS parameters of /ns".
  std::string source() const { return "ROS parameters of " + nh_.getNamespace(); }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw wheelchair_hw::ConfigError(source(), "~" + key, what);
  }

 private:
  bool get(const std::string& key, XmlRpc::XmlRpcValue& v) const { return nh_.hasParam(key) && nh_.getParam(key, v); }
  double toNumber(const std::string& key, XmlRpc::XmlRpcValue& v) const;
  YAML::Node toYaml(const std::string& key, XmlRpc::XmlRpcValue& v) const;

  ros::NodeHandle nh_;
};

}  // namespace slam_plugins
