#include "slam_plugins/backend_registry.h"

#include <functional>
#include <stdexcept>
#include <utility>

// Every backend, by the name its plugin and configuration use.
// (Each backend adds its include and one line to kBackends.)

namespace slam_plugins {

namespace {
using Factory = std::function<std::unique_ptr<SlamBackend>()>;

template <typename T>
Factory make() {
  return [] { return std::unique_ptr<SlamBackend>(new T()); };
}

const std::vector<std::pair<std::string, Factory>>& backends() {
  static const std::vector<std::pair<std::string, Factory>> kBackends = {
  };
  return kBackends;
}
}  // namespace

std::unique_ptr<SlamBackend> BackendRegistry::create(const std::string& name) {
  for (const auto& b : backends()) {
    if (b.first == name) return b.second();
  }
  std::string list;
  for (const auto& b : backends()) list += (list.empty() ? "" : ", ") + b.first;
  throw std::invalid_argument("unknown SLAM backend '" + name + "' (known: " + list + ")");
}

std::vector<std::string> BackendRegistry::names() {
  std::vector<std::string> out;
  for (const auto& b : backends()) out.push_back(b.first);
  return out;
}

}  // namespace slam_plugins
