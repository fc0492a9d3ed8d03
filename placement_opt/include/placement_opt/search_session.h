#pragma once

#include <cstddef>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "placement_opt/evaluator.h"
#include "placement_opt/state_space.h"
#include "placement_opt/trace.h"

namespace placement_opt {

// What the optimisers other than the hill-climber share: one run's view of
// the evaluator. It records every score in the trace (with the budget used
// when it arrived) and remembers which states this run has asked for, so an
// optimiser can avoid spending budget on a state it already knows.
//
// "Asked for in this run" is deliberately not Evaluator::known(): known()
// also says yes to states a resumed run finds in the store, and a decision
// taken on it would make a resumed run differ from an uninterrupted one.
class SearchSession {
 public:
  // After this many evaluate() calls in a row that cost nothing, a method is
  // taken to have nothing left to try (every candidate it makes is known).
  static constexpr std::size_t kIdleLimit = 2000;

  SearchSession(Evaluator& evaluator, Trace& trace) : evaluator_(evaluator), trace_(trace) {}

  // The scores of `states`, in order, each recorded in the trace; shorter
  // when the budget ran out (then exhausted() is true).
  std::vector<Score> evaluate(const std::vector<PlacementState>& states);
  bool asked(const PlacementState& state) const { return asked_.count(state.key()) > 0; }
  // This run's score of an asked state (nullptr if not asked).
  const Score* find(const PlacementState& state) const;
  bool exhausted() const { return evaluator_.exhausted(); }
  // True when the last kIdleLimit calls cost nothing.
  bool idle() const { return idle_calls_ >= kIdleLimit; }
  std::size_t used() const { return evaluator_.used(); }
  std::size_t budget() const { return evaluator_.budget(); }
  Trace& trace() { return trace_; }

  // A uniformly random valid state this run has not asked for and that is not
  // in `also_avoid` (keys), if one turns up within `tries` draws.
  bool freshRandom(const StateSpace& space, std::mt19937_64& rng, PlacementState& out,
                   const std::vector<std::string>& also_avoid = {}, int tries = 500) const;

  // The value optimisers minimise: a failed evaluation counts as +infinity.
  static double value(const Score& score);

 private:
  Evaluator& evaluator_;
  Trace& trace_;
  std::unordered_map<std::string, Score> asked_;
  std::size_t idle_calls_ = 0;
};

}  // namespace placement_opt
