#include "slam_plugins/backend_registry.h"

#include <algorithm>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "slam_plugins/graph_slam.h"
#include "slam_plugins/likelihood_field_slam.h"
#include "slam_plugins/particle_filter_slam.h"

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
      {"likelihood_field", make<LikelihoodFieldSlam>()},
      {"graph", make<GraphSlam>()},
      {"particle_filter", make<ParticleFilterSlam>()},
  };
  return kBackends;
}

// Backends in libraries slam_core does not link (name, library): valid in
// configurations; created once their library has called BackendRegistry::add.
const std::vector<std::pair<std::string, std::string>>& elsewhere() {
  static const std::vector<std::pair<std::string, std::string>> kElsewhere = {
      {"mrpt_icp", "slam_mrpt (MrptBackends::registerAll())"},
      {"mrpt_rbpf", "slam_mrpt (MrptBackends::registerAll())"},
  };
  return kElsewhere;
}

std::mutex& addedMutex() {
  static std::mutex m;
  return m;
}
std::vector<std::pair<std::string, Factory>>& added() {
  static std::vector<std::pair<std::string, Factory>> kAdded;
  return kAdded;
}
}  // namespace

void BackendRegistry::add(const std::string& name, Factory factory) {
  std::lock_guard<std::mutex> lock(addedMutex());
  for (auto& a : added()) {
    if (a.first == name) {
      a.second = std::move(factory);
      return;
    }
  }
  added().emplace_back(name, std::move(factory));
}

std::unique_ptr<SlamBackend> BackendRegistry::create(const std::string& name) {
  for (const auto& b : backends()) {
    if (b.first == name) return b.second();
  }
  {
    std::lock_guard<std::mutex> lock(addedMutex());
    for (const auto& a : added()) {
      if (a.first == name) return a.second();
    }
  }
  for (const auto& e : elsewhere()) {
    if (e.first == name) {
      throw std::invalid_argument("SLAM backend '" + name + "' is built in " + e.second +
                                  ": link that library and register it, or construct the class directly");
    }
  }
  std::string list;
  for (const auto& n : names()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown SLAM backend '" + name + "' (known: " + list + ")");
}

std::vector<std::string> BackendRegistry::names() {
  std::vector<std::string> out;
  auto push = [&out](const std::string& n) {
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  };
  for (const auto& b : backends()) push(b.first);
  for (const auto& e : elsewhere()) push(e.first);
  std::lock_guard<std::mutex> lock(addedMutex());
  for (const auto& a : added()) push(a.first);
  return out;
}

}  // namespace slam_plugins
