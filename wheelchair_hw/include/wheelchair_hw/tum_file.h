#pragma once

#include <string>
#include <vector>

#include "wheelchair_hw/stamped_pose.h"

namespace wheelchair_hw {

// TUM trajectory text files ("t x y z qx qy qz qw" per line), as evo and
// the TUM tools read them. Planar poses: z = 0, rotation about z only.
class TumFile {
 public:
  static std::string format(const std::vector<wheelchair_hw::StampedPose>& poses);
  // Writes atomically.
  static void write(const std::string& path, const std::vector<wheelchair_hw::StampedPose>& poses);
  // Throws wheelchair_hw::ConfigError naming the file and line on bad input.
  static std::vector<wheelchair_hw::StampedPose> read(const std::string& path);
};

}  // namespace wheelchair_hw
