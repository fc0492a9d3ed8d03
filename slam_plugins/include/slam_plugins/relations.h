#pragma once

#include <string>
#include <vector>

#include "wheelchair_hw/pose2d.h"

namespace slam_plugins {

// One relation of the Kümmerle et al. (2009) benchmark: the reference motion
// from the pose at t1 to the pose at t2, expressed in the frame of the pose
// at t1 (pose(t1)⁻¹ ⊕ pose(t2)).
//
// Order of the stamps: t2 < t1 is allowed and means exactly what the formula
// says, the motion from the later pose back to the earlier one in the later
// pose's frame; it is used as written (nothing is swapped). The intel file
// has 6 such lines, and the odometry in intel.sort.bag agrees with them read
// literally (see slam_plugins/README.md). timeOrdered() gives the same
// constraint with t1 <= t2 and the inverse motion, for code that wants time
// order; evaluating that instead changes the rotational error not at all and
// the translational error only by a term of the order of
// |rotation error| × |motion| (RelativeError uses the relation as written).
struct Relation {
  double t1 = 0.0;
  double t2 = 0.0;
  wheelchair_hw::Pose2D motion;
  int line = 0;  // line in the relations file (0: not from a file)

  bool reversed() const { return t2 < t1; }
  // (min(t1, t2), max(t1, t2)) with the motion inverted when reversed().
  Relation timeOrdered() const;
};

// Relations text files: one relation per line,
// `timestamp1 timestamp2 x y z roll pitch yaw` (s, m, rad). z, roll and pitch
// must be numbers but are ignored (the benchmark is planar); blank lines and
// lines starting with '#' are skipped. Any other line with a field count
// other than 8, a field that is not a number, or a NaN/inf throws
// wheelchair_hw::ConfigError naming the file and "line N".
class RelationsFile {
 public:
  static std::vector<Relation> read(const std::string& path);
  // `name` is what errors call the text (e.g. its file name).
  static std::vector<Relation> parse(const std::string& text, const std::string& name);
  // z = roll = pitch = 0; stamps with 6 decimals, motion with 9 significant digits.
  static std::string format(const std::vector<Relation>& relations);
  // Writes atomically.
  static void write(const std::string& path, const std::vector<Relation>& relations);
};

}  // namespace slam_plugins
