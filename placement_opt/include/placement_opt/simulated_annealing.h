#pragma once

#include "placement_opt/optimiser.h"

namespace placement_opt {

// Simulated annealing (Kirkpatrick et al. 1983) on the neighbourhood of
// Table 4.2. Each step proposes a batch of distinct random neighbours of the
// current state (evaluated together, so the workers have something to share)
// and scans them in order with the Metropolis rule: the first accepted one
// becomes the current state and the rest of the batch is dropped.
//
// The temperature needs no tuning to the objective's scale: until
// `calibration_moves` uphill moves have been seen the walk only descends,
// then T0 is set so that the median uphill move seen is accepted with
// probability `initial_acceptance`. T falls geometrically per scanned
// proposal, from T0 to T0 * `final_ratio` in `cycle_steps`. A cycle ends
// there or after `stall_steps` rejections in a row; the next one reheats to
// T0 * `reheat_ratio` from the best state so far, and after
// `reheats_per_restart` cycles without a new best the walk restarts from a
// random state at T0. It runs until the budget is spent.
class SimulatedAnnealing : public Optimiser {
 public:
  struct Options {
    int batch = 4;                    // proposals per batch (not the workers: results must not depend on them)
    double initial_acceptance = 0.5;  // P(accept the median uphill move) at T0
    int calibration_moves = 3;        // uphill moves seen before T0 is set
    double final_ratio = 1e-3;        // T at the end of a cycle, over T0
    int cycle_steps = 120;            // scanned proposals from T0 to T0 * final_ratio
    int stall_steps = 30;             // rejections in a row that end a cycle
    double reheat_ratio = 0.3;        // a reheat starts at T0 * reheat_ratio, from the best state
    int reheats_per_restart = 2;      // cycles without a new best before a random restart
  };
  SimulatedAnnealing() = default;
  explicit SimulatedAnnealing(const Options& options) : options_(options) {}
  std::string name() const override { return "simulated_annealing"; }
  void configure(const wheelchair_hw::ConfigReader& reader) override;
  const Options& options() const { return options_; }
  void run(const StateSpace& space, Evaluator& evaluator, uint64_t seed, Trace& trace) override;

 private:
  Options options_;
};

}  // namespace placement_opt
