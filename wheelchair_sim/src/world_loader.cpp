#include "wheelchair_sim/world_loader.h"

#include <sys/stat.h>

#include <cstdlib>
#include <sstream>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_sim/grid_world.h"
#include "wheelchair_sim/octomap_world.h"

namespace wheelchair_sim {

namespace {
bool isFile(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

std::vector<std::string> WorldLoader::searchPath() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("WHEELCHAIR_WORLDS")) {
    std::stringstream ss(env);
    std::string dir;
    while (std::getline(ss, dir, ':')) {
      if (!dir.empty()) dirs.push_back(dir);
    }
  }
#ifdef WHEELCHAIR_WORLDS_DIR
  dirs.push_back(WHEELCHAIR_WORLDS_DIR);
#endif
  return dirs;
}

std::string WorldLoader::resolve(const std::string& name_or_path) {
  if (name_or_path.find('/') != std::string::npos || endsWith(name_or_path, ".yaml") ||
      endsWith(name_or_path, ".bt") || endsWith(name_or_path, ".ot")) {
    if (!isFile(name_or_path)) throw wheelchair_hw::ConfigError(name_or_path, "", "world file not found");
    return name_or_path;
  }
  std::string tried;
  for (const std::string& dir : searchPath()) {
    for (const char* ext : {".yaml", ".bt", ".ot"}) {
      const std::string candidate = dir + "/" + name_or_path + ext;
      if (isFile(candidate)) return candidate;
    }
    tried += (tried.empty() ? "" : ", ") + dir;
  }
  throw wheelchair_hw::ConfigError(name_or_path, "--world",
                                   "no world of that name (searched: " + (tried.empty() ? "nothing" : tried) +
                                       "; set WHEELCHAIR_WORLDS or give a path)");
}

std::shared_ptr<World> WorldLoader::load(const std::string& name_or_path) {
  const std::string path = resolve(name_or_path);
  if (endsWith(path, ".bt") || endsWith(path, ".ot")) return OctomapWorld::load(path);
  return std::make_shared<GridWorld>(GridWorld::load(path));
}

}  // namespace wheelchair_sim
