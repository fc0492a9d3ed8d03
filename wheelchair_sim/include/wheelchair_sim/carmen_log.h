#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "wheelchair_hw/pose2d.h"

namespace wheelchair_sim {

// The laser scans of a CARMEN log file (plain text or gzip).
//
// Read messages:
//   FLASER n r_1 .. r_n x y theta odom_x odom_y odom_theta ipc_timestamp [host [logger_timestamp]]
//     The old front-laser format. It states no angles: the first beam points
//     right (-90 degrees) and the beams are a whole fraction of 180 degrees
//     apart, pi / n for an even n, pi / (n - 1) for an odd n. So 181 or 361
//     beams span -90..+90 degrees, while 180 (intel, aces) or 360 (fr079)
//     beams stop one step short of +90, as GMapping's CARMEN reader has it.
//     Checked on the radish logs: with pi / (n - 1) for the 180-beam intel
//     log only 88 % instead of 90 % of the logged beams are reproduced within
//     15 cm by the built map (aces: 82 % instead of 85 %), and shifting the
//     beams by +-0.5 degrees makes every log worse.
//   ROBOTLASER1 type start_angle fov resolution max_range accuracy remission_mode
//               n r_1 .. r_n m e_1 .. e_m laser_x laser_y laser_theta robot_x robot_y
//               robot_theta tv rv forward_safety side_safety turn_axis ipc_timestamp
//               [host [logger_timestamp]]
//     Beam i points at start_angle + i * resolution.
// A log normally holds one of them; when it holds both (CARMEN's logger can
// write both for the same laser), only the FLASER scans are used so that no
// scan counts twice.
//
// Skipped: empty lines, '#' comments, and every other message (PARAM, ODOM,
// NEFF, SYNC, RAWLASER*, TRUEPOS, ...). A malformed FLASER or ROBOTLASER1
// line is a wheelchair_hw::ConfigError with the file, the key "line N"
// (1-based) and what is wrong.
class CarmenLog {
 public:
  struct Scan {
    int line = 0;              // where in the log it came from (1-based)
    double stamp = 0.0;        // ipc timestamp (s)
    wheelchair_hw::Pose2D pose;  // laser pose in the map frame (corrected in these logs)
    wheelchair_hw::Pose2D odom;  // laser pose in the odometry frame
    double angle_min = 0.0;    // angle of beam 0 in the laser frame (rad)
    double angle_increment = 0.0;
    // Ranges as logged (m), including the sensor's "no return" value (the
    // laser's maximum, e.g. 81.91); the consumer decides what is usable.
    std::vector<float> ranges;

    double angle(std::size_t i) const { return angle_min + static_cast<double>(i) * angle_increment; }
  };

  // Throws wheelchair_hw::ConfigError when the file cannot be read or a laser
  // line is malformed.
  static CarmenLog read(const std::string& path);

  const std::string& path() const { return path_; }
  const std::vector<Scan>& scans() const { return scans_; }
  // Lines read, and lines skipped as comments or other message types.
  int lineCount() const { return lines_; }
  int skippedLines() const { return skipped_; }

 private:
  std::string path_;
  std::vector<Scan> scans_;
  int lines_ = 0;
  int skipped_ = 0;
};

}  // namespace wheelchair_sim
