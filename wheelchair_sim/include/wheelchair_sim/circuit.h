#pragma once

#include <memory>
#include <string>

#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/velocity_command.h"
#include "wheelchair_hw/wheelchair_model.h"

namespace wheelchair_sim {

// What drives the chair round a course: given the time and the chair's true
// pose, the next cmd_vel. Controllers follow ground truth, so every sensor
// configuration drives the very same course.
class Circuit {
 public:
  virtual ~Circuit() = default;
  virtual std::string name() const = 0;
  // Where the chair starts; false when the world's default start applies.
  virtual bool start(wheelchair_hw::Pose2D& pose) const = 0;
  virtual wheelchair_hw::VelocityCommand command(double time, const wheelchair_hw::Pose2D& pose) = 0;
  virtual bool finished() const = 0;
  // Simulated seconds after which a run is stopped even if unfinished.
  virtual double timeLimit() const = 0;

  // "back_and_forth" (the dissertation's small-room circuit) or a circuit
  // YAML file (type: back_and_forth | waypoints | cmd_vel_replay). Throws
  // wheelchair_hw::ConfigError naming the file and key.
  static std::unique_ptr<Circuit> load(const std::string& name_or_path,
                                       const wheelchair_hw::WheelchairModel& model);
};

}  // namespace wheelchair_sim
