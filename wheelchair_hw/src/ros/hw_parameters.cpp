#include "hw_parameters.h"

#include <xmlrpcpp/XmlRpcValue.h>

#include <cctype>
#include <cmath>
#include <sstream>

#include "wheelchair_hw/config_error.h"

namespace wheelchair_hw {

bool HwParameters::get(const std::string& key, XmlRpc::XmlRpcValue& v) const {
  return nh_.hasParam(key) && nh_.getParam(key, v);
}

void HwParameters::fail(const std::string& key, const std::string& what) const {
  throw ConfigError("ROS parameters of " + nh_.getNamespace(), "~" + key, what);
}

double HwParameters::toNumber(const std::string& key, XmlRpc::XmlRpcValue& v) const {
  double d = 0.0;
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

std::string HwParameters::text(const std::string& key, const std::string& fallback) const {
  XmlRpc::XmlRpcValue v;
  if (!get(key, v)) return fallback;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeString) fail(key, "expected a string");
  return static_cast<std::string>(v);
}

std::string HwParameters::requiredText(const std::string& key) const {
  if (!has(key)) fail(key, "is required");
  const std::string s = text(key, "");
  if (s.empty()) fail(key, "must not be empty");
  return s;
}

double HwParameters::number(const std::string& key, double fallback) const {
  XmlRpc::XmlRpcValue v;
  if (!get(key, v)) return fallback;
  return toNumber(key, v);
}

double HwParameters::positive(const std::string& key, double fallback) const {
  const double d = number(key, fallback);
  if (!(d > 0.0)) fail(key, "must be > 0");
  return d;
}

int HwParameters::integer(const std::string& key, int fallback) const {
  XmlRpc::XmlRpcValue v;
  if (!get(key, v)) return fallback;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeInt) fail(key, "expected an integer");
  return static_cast<int>(v);
}

bool HwParameters::boolean(const std::string& key, bool fallback) const {
  XmlRpc::XmlRpcValue v;
  if (!get(key, v)) return fallback;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean) fail(key, "expected true or false");
  return static_cast<bool>(v);
}

std::string HwParameters::choice(const std::string& key, const std::string& fallback,
                                 const std::vector<std::string>& choices) const {
  const std::string s = text(key, fallback);
  std::string list;
  for (const std::string& c : choices) {
    if (c == s) return s;
    list += (list.empty() ? "" : ", ") + c;
  }
  fail(key, "unknown value '" + s + "' (expected one of: " + list + ")");
}

std::vector<std::string> HwParameters::names(const std::string& key,
                                             const std::vector<std::string>& fallback) const {
  XmlRpc::XmlRpcValue v;
  if (!get(key, v)) return fallback;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) fail(key, "expected a list of names");
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (int i = 0; i < v.size(); ++i) {
    const std::string where = key + "[" + std::to_string(i) + "]";
    if (v[i].getType() != XmlRpc::XmlRpcValue::TypeString) fail(where, "expected a name (string)");
    const std::string name = static_cast<std::string>(v[i]);
    if (name.empty()) fail(where, "must not be empty");
    if (name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") !=
            std::string::npos ||
        !std::isalpha(static_cast<unsigned char>(name[0]))) {
      fail(where, "'" + name + "' is not a valid name (letters, digits, _; a letter first)");
    }
    if (!seen.insert(name).second) fail(where, "'" + name + "' is listed twice");
    out.push_back(name);
  }
  return out;
}

std::map<std::string, std::string> HwParameters::scalars(const std::string& group) const {
  std::map<std::string, std::string> out;
  XmlRpc::XmlRpcValue v;
  if (!get(group, v)) return out;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct) fail(group, "expected a group of parameters");
  for (auto it = v.begin(); it != v.end(); ++it) {
    const std::string key = group + "/" + it->first;
    XmlRpc::XmlRpcValue& item = it->second;
    switch (item.getType()) {
      case XmlRpc::XmlRpcValue::TypeString:
        out[it->first] = static_cast<std::string>(item);
        break;
      case XmlRpc::XmlRpcValue::TypeInt:
        out[it->first] = std::to_string(static_cast<int>(item));
        break;
      case XmlRpc::XmlRpcValue::TypeDouble: {
        std::ostringstream text;
        text.precision(17);
        text << static_cast<double>(item);
        out[it->first] = text.str();
        break;
      }
      case XmlRpc::XmlRpcValue::TypeBoolean:
        out[it->first] = static_cast<bool>(item) ? "true" : "false";
        break;
      default:
        fail(key, "expected a single value (string, number or boolean)");
    }
  }
  return out;
}

std::vector<std::string> HwParameters::unknown(const std::string& group, const std::set<std::string>& known) const {
  std::vector<std::string> names, out;
  if (!nh_.getParamNames(names)) return out;
  const std::string prefix = nh_.getNamespace() + "/" + (group.empty() ? "" : group + "/");
  for (const std::string& n : names) {
    if (n.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = n.substr(prefix.size());
    const std::string first = rest.substr(0, rest.find('/'));
    if (!known.count(first)) out.push_back("~" + (group.empty() ? "" : group + "/") + rest);
  }
  return out;
}

}  // namespace wheelchair_hw
