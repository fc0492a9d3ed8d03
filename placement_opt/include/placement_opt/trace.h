#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "placement_opt/placement_state.h"
#include "placement_opt/score.h"

namespace placement_opt {

// What an optimiser did, for the report: every score it looked at (in order,
// with the budget used so far), the best so far, and its runs (a hill-climber
// restart, a GA generation's best, ...) with the state each ended at.
class Trace {
 public:
  struct Step {
    std::size_t evaluations = 0;  // budget used when this score arrived
    PlacementState state;
    Score score;
  };
  struct Run {
    PlacementState start, end;
    Score end_score;
    std::size_t moves = 0;  // improving moves (hill-climber) or iterations
  };

  void record(std::size_t evaluations, const PlacementState& state, const Score& score);
  void addRun(const Run& run) { runs_.push_back(run); }

  const std::vector<Step>& steps() const { return steps_; }
  const std::vector<Run>& runs() const { return runs_; }
  bool hasBest() const { return has_best_; }
  const PlacementState& best() const { return best_; }
  const Score& bestScore() const { return best_score_; }
  // (evaluations used, best value so far) after each improvement.
  const std::vector<std::pair<std::size_t, double>>& convergence() const { return convergence_; }

 private:
  std::vector<Step> steps_;
  std::vector<Run> runs_;
  bool has_best_ = false;
  PlacementState best_;
  Score best_score_;
  std::vector<std::pair<std::size_t, double>> convergence_;
};

}  // namespace placement_opt
