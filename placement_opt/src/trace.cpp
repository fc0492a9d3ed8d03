#include "placement_opt/trace.h"

namespace placement_opt {

void Trace::record(std::size_t evaluations, const PlacementState& state, const Score& score) {
  steps_.push_back({evaluations, state, score});
  if (score.ok && (!has_best_ || score.value < best_score_.value)) {
    has_best_ = true;
    best_ = state;
    best_score_ = score;
    convergence_.push_back({evaluations, score.value});
  }
}

}  // namespace placement_opt
