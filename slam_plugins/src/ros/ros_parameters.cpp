#include "ros_parameters.h"

#include <cmath>

namespace slam_plugins {

std::string RosParameters::text(const std::string& key, const std::string& fallback) const {
  XmlRpc::XmlRpcValue v;
  if (!get(key, v)) return fallback;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeString) fail(key, "expected a string");
  return static_cast<std::string>(v);
}

double RosParameters::toNumber(const std::string& key, XmlRpc::XmlRpcValue& v) const {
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

double RosParameters::number(const std::string& key, double fallback) const {
  XmlRpc::XmlRpcValue v;
  if (!get(key, v)) return fallback;
  return toNumber(key, v);
}

bool RosParameters::boolean(const std::string& key, bool fallback) const {
  XmlRpc::XmlRpcValue v;
  if (!get(key, v)) return fallback;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean) fail(key, "expected true or false");
  return static_cast<bool>(v);
}

std::vector<std::string> RosParameters::names(const std::string& key, const std::vector<std::string>& fallback) const {
  XmlRpc::XmlRpcValue v;
  if (!get(key, v)) return fallback;
  std::vector<std::string> out;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
    const std::string s = static_cast<std::string>(v);
    std::string word;
    for (char c : s + " ") {
      if (c == ' ' || c == ',' || c == '\t' || c == '\n') {
        if (!word.empty()) out.push_back(word);
        word.clear();
      } else {
        word += c;
      }
    }
  } else if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    for (int i = 0; i < v.size(); ++i) {
      if (v[i].getType() != XmlRpc::XmlRpcValue::TypeString) {
        fail(key, "item " + std::to_string(i) + " is not a string");
      }
      out.push_back(static_cast<std::string>(v[i]));
    }
  } else {
    fail(key, "expected a list of names");
  }
  if (out.empty()) fail(key, "the list is empty");
  return out;
}

YAML::Node RosParameters::toYaml(const std::string& key, XmlRpc::XmlRpcValue& v) const {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return YAML::Node(static_cast<bool>(v));
    case XmlRpc::XmlRpcValue::TypeInt:
      return YAML::Node(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble:
      return YAML::Node(static_cast<double>(v));
    case XmlRpc::XmlRpcValue::TypeString:
      return YAML::Node(static_cast<std::string>(v));
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (int i = 0; i < v.size(); ++i) seq.push_back(toYaml(key + "[" + std::to_string(i) + "]", v[i]));
      return seq;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node map(YAML::NodeType::Map);
      for (auto& item : v) map[item.first] = toYaml(key + "/" + item.first, item.second);
      return map;
    }
    default:
      fail(key, "has a type that YAML cannot hold (date or binary)");
  }
}

YAML::Node RosParameters::yaml(const std::set<std::string>& skip) const {
  YAML::Node root(YAML::NodeType::Map);
  XmlRpc::XmlRpcValue all;
  if (!nh_.getParam(nh_.getNamespace(), all) || all.getType() != XmlRpc::XmlRpcValue::TypeStruct) return root;
  for (auto& item : all) {
    if (skip.count(item.first)) continue;
    root[item.first] = toYaml(item.first, item.second);
  }
  return root;
}

std::vector<std::string> RosParameters::unknown(const std::set<std::string>& known) const {
  std::vector<std::string> names, out;
  if (!nh_.getParamNames(names)) return out;
  const std::string prefix = nh_.getNamespace() + "/";
  std::set<std::string> seen;
  for (const std::string& n : names) {
    if (n.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = n.substr(prefix.size());
    const std::string first = rest.substr(0, rest.find('/'));
    if (!known.count(first) && seen.insert(first).second) out.push_back("~" + first);
  }
  return out;
}

}  // namespace slam_plugins
