#pragma once

#include "placement_opt/optimiser.h"

namespace placement_opt {

// The dissertation's Algorithm 3: steepest-ascent hill-climbing (here
// descent: the objective is minimised) with random restarts. From a random
// state, evaluate every neighbour, move to the best one that improves, stop
// when none does; then restart, at least `restarts` times or until the
// budget is spent. Visited states come from the evaluator's cache (the
// dissertation's visited_positions); with common random numbers a state's
// score does not change between visits, so keeping the cache across restarts
// (the dissertation cleared it) changes no decision, only saves evaluations.
class HillClimber : public Optimiser {
 public:
  struct Options {
    int restarts = 80;  // the dissertation's minimum; more while budget remains
    bool stop_after_restarts = false;  // true: exactly `restarts` runs
  };
  HillClimber() = default;
  explicit HillClimber(const Options& options) : options_(options) {}
  std::string name() const override { return "hill_climber"; }
  void configure(const wheelchair_hw::ConfigReader& reader) override;
  const Options& options() const { return options_; }
  void run(const StateSpace& space, Evaluator& evaluator, uint64_t seed, Trace& trace) override;

 private:
  Options options_;
};

}  // namespace placement_opt
