#pragma once

#include <cstdint>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/wheel_state.h"
#include "wheelchair_hw/wheelchair_model.h"

namespace wheelchair_hw {

// Differential-drive dead reckoning from wheel encoder counts (or wheel
// velocities when a base reports no counts), in the odom frame (REP-103:
// x forward, y left, theta counter-clockwise). Counters that wrap at
// counter_bits are unwrapped: each delta is taken modulo 2^counter_bits.
class DiffDriveOdometry {
 public:
  struct Options {
    double wheel_separation = 0.572;     // m
    double wheel_diameter = 0.368;       // m
    double ticks_per_revolution = 4096;  // encoder counts per wheel turn
    int counter_bits = 32;               // width of the encoder counters (1..64)
    double velocity_smoothing = 0.0;     // 0 = raw velocities; else low-pass weight of the old value

    static Options fromModel(const WheelchairModel& model);
  };

  DiffDriveOdometry();
  explicit DiffDriveOdometry(Options options);

  // Integrates one reading; the first only sets the reference. False when the
  // reading was not used (no data, time going backwards).
  bool update(const WheelState& state);
  void reset(const Pose2D& pose = Pose2D());

  const Pose2D& pose() const { return pose_; }
  double linearVelocity() const { return linear_; }    // m/s
  double angularVelocity() const { return angular_; }  // rad/s
  double distance() const { return distance_; }        // m travelled (absolute)
  const Options& options() const { return options_; }

  // now - before for a counter of `bits` bits that may have wrapped once.
  static int64_t wrapDelta(int64_t now, int64_t before, int bits);

 private:
  void integrate(double left_m, double right_m, double dt);

  Options options_;
  Pose2D pose_;
  bool initialised_ = false;
  double last_stamp_ = 0.0;
  int64_t last_left_ = 0;
  int64_t last_right_ = 0;
  double linear_ = 0.0;
  double angular_ = 0.0;
  double distance_ = 0.0;
};

}  // namespace wheelchair_hw
