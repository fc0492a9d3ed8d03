#pragma once

#include <memory>
#include <string>
#include <vector>

#include "wheelchair_sim/world.h"

namespace wheelchair_sim {

// Finds and loads a world by path or by name. A name is looked up as
// "<dir>/<name>.yaml" (2D map_server map) or "<dir>/<name>.bt" / ".ot"
// (OctoMap) in the search directories: $WHEELCHAIR_WORLDS (colon-separated),
// then the worlds generated in the build tree.
class WorldLoader {
 public:
  static std::vector<std::string> searchPath();
  // The file a name or path refers to; throws ConfigError when none exists.
  static std::string resolve(const std::string& name_or_path);
  static std::shared_ptr<World> load(const std::string& name_or_path);
};

}  // namespace wheelchair_sim
