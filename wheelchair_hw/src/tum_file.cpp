#include "wheelchair_hw/tum_file.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "wheelchair_hw/atomic_file.h"
#include "wheelchair_hw/config_error.h"

namespace wheelchair_hw {

using wheelchair_hw::StampedPose;

std::string TumFile::format(const std::vector<StampedPose>& poses) {
  std::string out;
  out.reserve(poses.size() * 80);
  char line[256];
  for (const StampedPose& p : poses) {
    const double half = 0.5 * p.pose.theta;
    std::snprintf(line, sizeof(line), "%.6f %.9g %.9g 0 0 0 %.9g %.9g\n", p.stamp, p.pose.x, p.pose.y,
                  std::sin(half), std::cos(half));
    out += line;
  }
  return out;
}

void TumFile::write(const std::string& path, const std::vector<StampedPose>& poses) {
  wheelchair_hw::AtomicFile::write(path, format(poses));
}

std::vector<StampedPose> TumFile::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw wheelchair_hw::ConfigError(path, "", "cannot open TUM trajectory file");
  std::vector<StampedPose> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    double t, x, y, z, qx, qy, qz, qw;
    if (!(fields >> t >> x >> y >> z >> qx >> qy >> qz >> qw)) {
      throw wheelchair_hw::ConfigError(path, "line " + std::to_string(number), "expected 't x y z qx qy qz qw'");
    }
    const double norm = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
    if (!std::isfinite(t + x + y + norm) || norm < 1e-9) {
      throw wheelchair_hw::ConfigError(path, "line " + std::to_string(number), "values must be finite, quaternion non-zero");
    }
    // Yaw of the rotation (planar poses); exact for quaternions of any length, as evo normalises.
    const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), qw * qw + qx * qx - qy * qy - qz * qz);
    out.push_back({t, {x, y, yaw}});
  }
  return out;
}

}  // namespace wheelchair_hw
