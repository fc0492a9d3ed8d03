#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "wheelchair_hw/config_error.h"

namespace wheelchair_hw {

// Reads typed values from one YAML map, checking types, finiteness and
// unknown keys; every error names the file and the full key path.
class ConfigReader {
 public:
  ConfigReader(std::string file, YAML::Node node, std::string path = "");

  // Reads a whole file; a missing or unreadable file is a ConfigError.
  static std::string readText(const std::string& file);
  // Parses YAML text; a syntax error or an empty document is a ConfigError.
  static YAML::Node parse(const std::string& text, const std::string& file);
  static YAML::Node loadFile(const std::string& file) { return parse(readText(file), file); }

  bool has(const std::string& key) const;
  double number(const std::string& key) const;
  double number(const std::string& key, double fallback) const;
  int integer(const std::string& key, int fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  // A list of [x, y] pairs.
  std::vector<std::pair<double, double>> points(const std::string& key) const;
  ConfigReader child(const std::string& key) const;
  std::vector<ConfigReader> list(const std::string& key) const;

  // Fails on any key of this map not in `allowed`.
  void allowOnly(std::initializer_list<const char*> allowed) const;
  void allowOnly(const std::vector<const char*>& allowed) const;

  // Throws a ConfigError about `key` of this map.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  std::string keyPath(const std::string& key) const;
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node get(const std::string& key) const;
  std::string file_;
  YAML::Node node_;
  std::string path_;
};

}  // namespace wheelchair_hw
