#include "wheelchair_sim/cmd_vel_replay_circuit.h"

#include <stdexcept>

namespace wheelchair_sim {

using wheelchair_hw::Pose2D;
using wheelchair_hw::VelocityCommand;

CmdVelReplayCircuit::CmdVelReplayCircuit(std::string name, std::vector<Entry> entries, bool has_start,
                                         const Pose2D& start, double hold_last_s)
    : name_(std::move(name)), entries_(std::move(entries)), has_start_(has_start), start_(start),
      hold_last_s_(hold_last_s) {
  if (entries_.empty()) throw std::invalid_argument("a cmd_vel replay needs at least one command");
  for (std::size_t i = 1; i < entries_.size(); ++i) {
    if (entries_[i].time < entries_[i - 1].time) {
      throw std::invalid_argument("command " + std::to_string(i) + " goes back in time");
    }
  }
}

bool CmdVelReplayCircuit::start(Pose2D& pose) const {
  if (has_start_) pose = start_;
  return has_start_;
}

VelocityCommand CmdVelReplayCircuit::command(double time, const Pose2D&) {
  while (next_ < entries_.size() && entries_[next_].time <= time + 1e-9) ++next_;
  if (time > entries_.back().time + hold_last_s_ + 1e-9) finished_ = true;
  if (next_ == 0 || finished_) return {0.0, 0.0};
  return entries_[next_ - 1].command;
}

double CmdVelReplayCircuit::timeLimit() const { return entries_.back().time + hold_last_s_ + 1.0; }

}  // namespace wheelchair_sim
