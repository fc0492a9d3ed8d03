#pragma once

// Typed reads of the Hw nodelet's private parameters. Every wrong type or
// value is a ConfigError naming the parameter (e.g. "~laser/baud"), so the
// nodelet can report it and stay down without crashing the manager.

#include <ros/node_handle.h>

#include <map>
#include <set>
#include <string>
#include <vector>

namespace wheelchair_hw {

class HwParameters {
 public:
  explicit HwParameters(const ros::NodeHandle& nh) : nh_(nh) {}

  bool has(const std::string& key) const { return nh_.hasParam(key); }

  std::string text(const std::string& key, const std::string& fallback) const;
  // A string that must be given and not be empty.
  std::string requiredText(const std::string& key) const;
  double number(const std::string& key, double fallback) const;
  double positive(const std::string& key, double fallback) const;  // > 0
  int integer(const std::string& key, int fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  // One of `choices`.
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices) const;
  // A list of non-empty, distinct names (each usable as a ROS name).
  std::vector<std::string> names(const std::string& key, const std::vector<std::string>& fallback) const;

  // The scalars (string, number, boolean) directly under `group`, as text;
  // a list or a nested group there is a ConfigError.
  std::map<std::string, std::string> scalars(const std::string& group) const;

  // Private parameters under `group` ("" for the top level) not in `known`.
  std::vector<std::string> unknown(const std::string& group, const std::set<std::string>& known) const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  bool get(const std::string& key, XmlRpc::XmlRpcValue& v) const;
  double toNumber(const std::string& key, XmlRpc::XmlRpcValue& v) const;

  ros::NodeHandle nh_;
};

}  // namespace wheelchair_hw
