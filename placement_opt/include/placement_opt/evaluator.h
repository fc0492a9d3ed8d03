#pragma once

#include <cstddef>
#include <vector>

#include "placement_opt/placement_state.h"
#include "placement_opt/score.h"

namespace placement_opt {

// What optimisers evaluate through: a batch of states in, their scores out,
// in order. A state evaluated before (in this run or an earlier one that was
// resumed) comes from the cache and costs nothing; each new state costs one
// unit of the budget. When the budget runs out mid-batch the rest of the
// batch is not evaluated: the returned vector is shorter. Implementations may
// evaluate a batch in parallel; the scores never depend on how.
class Evaluator {
 public:
  virtual ~Evaluator() = default;
  virtual std::vector<Score> evaluate(const std::vector<PlacementState>& states) = 0;
  Score evaluate(const PlacementState& state);
  virtual std::size_t used() const = 0;
  virtual std::size_t budget() const = 0;
  std::size_t remaining() const { return used() >= budget() ? 0 : budget() - used(); }
  bool exhausted() const { return remaining() == 0; }
  // Cached, free of charge?
  virtual bool known(const PlacementState& state) const = 0;
};

}  // namespace placement_opt
