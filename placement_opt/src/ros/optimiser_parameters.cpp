#include "optimiser_parameters.h"

#include <xmlrpcpp/XmlRpcValue.h>

#include "wheelchair_hw/config_error.h"

namespace placement_opt {

namespace {
class Reader {
 public:
  explicit Reader(const ros::NodeHandle& nh) : nh_(nh) {}

  std::string text(const std::string& key, const std::string* fallback) const {
    XmlRpc::XmlRpcValue v;
    if (!get(key, v)) {
      if (!fallback) fail(key, "required (not set)");
      return *fallback;
    }
    if (v.getType() != XmlRpc::XmlRpcValue::TypeString) fail(key, "expected a string");
    const std::string s = static_cast<std::string>(v);
    if (s.empty()) fail(key, fallback ? "must not be empty" : "required (empty)");
    return s;
  }

  int integer(const std::string& key, int fallback, int min) const {
    XmlRpc::XmlRpcValue v;
    if (!get(key, v)) return fallback;
    if (v.getType() != XmlRpc::XmlRpcValue::TypeInt) fail(key, "expected an integer");
    const int i = static_cast<int>(v);
    if (i < min) fail(key, "must be >= " + std::to_string(min));
    return i;
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw wheelchair_hw::ConfigError("ROS parameters of " + nh_.getNamespace(), "~" + key, what);
  }

 private:
  bool get(const std::string& key, XmlRpc::XmlRpcValue& v) const { return nh_.hasParam(key) && nh_.getParam(key, v); }
  const ros::NodeHandle& nh_;
};
}  // namespace

OptimiserParameters OptimiserParameters::read(const ros::NodeHandle& private_nh) {
  const Reader r(private_nh);
  OptimiserParameters p;
  p.config = r.text("config", nullptr);
  p.out_dir = r.text("out_dir", nullptr);
  p.budget = r.integer("budget", p.budget, 0);
  p.workers = r.integer("workers", p.workers, 1);
  p.frame_id = r.text("frame_id", &p.frame_id);
  return p;
}

}  // namespace placement_opt
