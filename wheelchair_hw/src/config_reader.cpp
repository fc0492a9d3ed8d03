#include "wheelchair_hw/config_reader.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace wheelchair_hw {

ConfigReader::ConfigReader(std::string file, YAML::Node node, std::string path)
    : file_(std::move(file)), node_(std::move(node)), path_(std::move(path)) {
  if (!node_.IsMap()) {
    throw ConfigError(file_, path_.empty() ? "(top level)" : path_, "expected a map of keys");
  }
}

std::string ConfigReader::readText(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file, "", "cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(file, "", "read error");
  return text.str();
}

YAML::Node ConfigReader::parse(const std::string& text, const std::string& file) {
  try {
    YAML::Node node = YAML::Load(text);
    if (!node || node.IsNull()) throw ConfigError(file, "", "file is empty");
    return node;
  } catch (const YAML::Exception& e) {
    std::ostringstream msg;
    msg << "YAML syntax error at line " << e.mark.line + 1 << ", column " << e.mark.column + 1
        << ": " << e.msg;
    throw ConfigError(file, "", msg.str());
  }
}

std::string ConfigReader::keyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void ConfigReader::fail(const std::string& key, const std::string& what) const {
  throw ConfigError(file_, keyPath(key), what);
}

bool ConfigReader::has(const std::string& key) const {
  return node_[key] && !node_[key].IsNull();
}

YAML::Node ConfigReader::get(const std::string& key) const {
  YAML::Node value = node_[key];
  if (!value || value.IsNull()) fail(key, "missing required key");
  return value;
}

double ConfigReader::number(const std::string& key) const {
  YAML::Node value = get(key);
  if (!value.IsScalar()) fail(key, "expected a number");
  double out = 0.0;
  try {
    out = value.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, got '" + value.Scalar() + "'");
  }
  if (!std::isfinite(out)) fail(key, "must be a finite number, got '" + value.Scalar() + "'");
  return out;
}

double ConfigReader::number(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

int ConfigReader::integer(const std::string& key, int fallback) const {
  if (!has(key)) return fallback;
  YAML::Node value = node_[key];
  if (!value.IsScalar()) fail(key, "expected an integer");
  try {
    return value.as<int>();
  } catch (const YAML::Exception&) {
    fail(key, "expected an integer, got '" + value.Scalar() + "'");
  }
}

bool ConfigReader::boolean(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  YAML::Node value = node_[key];
  try {
    return value.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false, got '" + (value.IsScalar() ? value.Scalar() : "") + "'");
  }
}

std::string ConfigReader::text(const std::string& key) const {
  YAML::Node value = get(key);
  if (!value.IsScalar()) fail(key, "expected a string");
  return value.Scalar();
}

std::string ConfigReader::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

std::vector<std::pair<double, double>> ConfigReader::points(const std::string& key) const {
  YAML::Node value = get(key);
  if (!value.IsSequence()) fail(key, "expected a list of [x, y] points");
  std::vector<std::pair<double, double>> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string where = key + "[" + std::to_string(i) + "]";
    YAML::Node p = value[i];
    if (!p.IsSequence() || p.size() != 2) fail(where, "expected [x, y]");
    double xy[2];
    for (int k = 0; k < 2; ++k) {
      try {
        xy[k] = p[k].as<double>();
      } catch (const YAML::Exception&) {
        fail(where, "expected numbers");
      }
      if (!std::isfinite(xy[k])) fail(where, "must be finite");
    }
    out.emplace_back(xy[0], xy[1]);
  }
  return out;
}

ConfigReader ConfigReader::child(const std::string& key) const {
  YAML::Node value = get(key);
  if (!value.IsMap()) fail(key, "expected a map of keys");
  return ConfigReader(file_, value, keyPath(key));
}

std::vector<ConfigReader> ConfigReader::list(const std::string& key) const {
  YAML::Node value = get(key);
  if (!value.IsSequence()) fail(key, "expected a list");
  std::vector<ConfigReader> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string where = keyPath(key) + "[" + std::to_string(i) + "]";
    if (!value[i].IsMap()) throw ConfigError(file_, where, "expected a map of keys");
    out.emplace_back(file_, value[i], where);
  }
  return out;
}

void ConfigReader::allowOnly(std::initializer_list<const char*> allowed) const {
  allowOnly(std::vector<const char*>(allowed));
}

void ConfigReader::allowOnly(const std::vector<const char*>& allowed) const {
  std::set<std::string> names(allowed.begin(), allowed.end());
  for (const auto& item : node_) {
    const std::string key = item.first.as<std::string>();
    if (!names.count(key)) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      fail(key, "unknown key (allowed: " + list + ")");
    }
  }
}

}  // namespace wheelchair_hw
