#pragma once

#include <vector>

#include "wheelchair_sim/circuit.h"

namespace wheelchair_sim {

// Replays a recorded cmd_vel sequence: each command holds from its time
// until the next one (zero-order hold); the run ends after the last.
class CmdVelReplayCircuit : public Circuit {
 public:
  struct Entry {
    double time = 0.0;
    wheelchair_hw::VelocityCommand command;
  };
  // Entries must be in non-decreasing time order.
  CmdVelReplayCircuit(std::string name, std::vector<Entry> entries, bool has_start,
                      const wheelchair_hw::Pose2D& start, double hold_last_s = 0.0);

  std::string name() const override { return name_; }
  bool start(wheelchair_hw::Pose2D& pose) const override;
  wheelchair_hw::VelocityCommand command(double time, const wheelchair_hw::Pose2D& pose) override;
  bool finished() const override { return finished_; }
  double timeLimit() const override;

 private:
  std::string name_;
  std::vector<Entry> entries_;
  bool has_start_;
  wheelchair_hw::Pose2D start_;
  double hold_last_s_;
  std::size_t next_ = 0;
  bool finished_ = false;
};

}  // namespace wheelchair_sim
