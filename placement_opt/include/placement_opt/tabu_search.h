#pragma once

#include "placement_opt/optimiser.h"

namespace placement_opt {

// Tabu search (Glover 1989) on the neighbourhood of Table 4.2. Each step
// evaluates the whole neighbourhood as one batch (or a random sample of
// `sample` neighbours when that is set) and moves to the best neighbour that
// is not tabu, even when it is worse than the current state.
//
// Tabu are move attributes: after a move changes one variable of a sensor
// from a to b, moves that set that variable back to a are tabu for `tenure`
// steps plus a random 0..`tenure_spread` (Taillard's robust tabu search). A
// tabu move is allowed anyway when it would beat the best state found so far
// (aspiration); when every move is tabu, the best one is taken. After
// `stall_steps` steps without improving on the best state of the current
// walk, the search restarts from a random state with an empty tabu list.
class TabuSearch : public Optimiser {
 public:
  struct Options {
    int tenure = 3;
    int tenure_spread = 2;
    int stall_steps = 12;
    int sample = 6;  // neighbours evaluated per step (a random candidate list); 0: all of them
  };
  TabuSearch() = default;
  explicit TabuSearch(const Options& options) : options_(options) {}
  std::string name() const override { return "tabu"; }
  void configure(const wheelchair_hw::ConfigReader& reader) override;
  const Options& options() const { return options_; }
  void run(const StateSpace& space, Evaluator& evaluator, uint64_t seed, Trace& trace) override;

 private:
  Options options_;
};

}  // namespace placement_opt
