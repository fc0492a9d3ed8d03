#pragma once

#include "placement_opt/optimiser.h"

namespace placement_opt {

// CMA-ES (Hansen's tutorial, "The CMA Evolution Strategy", 2016) on a
// continuous relaxation of the grids, with a margin for the integer nature of
// the search space and BIPOP restarts.
//
// Why this method: the objective is expensive, noisy and smooth at large
// scale with local minima at small scale, over 3 to 6 ordinal variables. A
// neighbourhood method moves one grid step at a time and gets trapped in the
// ripples; CMA-ES samples a whole population round a mean, ranks it (so the
// objective's scale and monotone distortions do not matter), and learns the
// step size and the variables' correlations (e.g. orientation against
// perimeter position) from the ranks, which averages noise over the
// population. Each generation is one batch of `population` states. Racing or
// successive halving needs repeated evaluations of one state at several
// fidelities; the Evaluator scores a state once (its repeats are inside the
// objective), so they do not fit it.
//
// Encoding, one coordinate per free variable of each sensor, in grid steps:
// perimeter position s / s_step and orientation yaw / yaw_step are periodic
// (round the chair, round the circle); FOV, range, height and resolution are
// (value - min) / step, reflected into [-0.5, n - 0.5] for n grid values.
// A sample is decoded and snap()ped onto the grids (orientation into its
// side's limits); two sensors decoded onto one position are moved apart along
// the perimeter. Samples ranked equal (the same grid state) are ordered by
// how far they lie from their grid point, which pulls the mean into the
// feasible region.
//
// The margin (after Hamano et al. 2022, "CMA-ES with margin"): a diagonal
// scaling A of the sampling keeps each coordinate's standard deviation at
// least as wide that a sample leaves the mean's grid cell with probability
// `margin` (default 1 / (N * population)), so the distribution never
// collapses onto one grid point; the adaptation of C and sigma is untouched.
//
// Restarts (Hansen 2009, BIPOP): a run ends after `stall_generations`
// generations without improving its best or `idle_generations` generations in
// a row that brought no state new to the run. Restarts alternate between a
// large-population regime (the population doubles each time, initial step
// sizes in full) and a small one (the default population or a little more,
// step sizes shrunk by up to 100), whichever has used less budget, each from
// a random mean.
class CmaEs : public Optimiser {
 public:
  struct Options {
    int population = 0;            // 0: 4 + floor(3 ln N)
    double initial_std = 0.3;      // initial std of each coordinate, as a fraction of its extent
    double margin = 0.0;           // 0: 1 / (N * population)
    int stall_generations = 15;    // generations without a new best of the run: restart
    int idle_generations = 3;      // generations in a row with no new state: restart
    bool bipop = true;             // false: IPOP (every restart doubles the population)
    int max_population_doublings = 5;
  };
  CmaEs() = default;
  explicit CmaEs(const Options& options) : options_(options) {}
  std::string name() const override { return "cma_es"; }
  void configure(const wheelchair_hw::ConfigReader& reader) override;
  const Options& options() const { return options_; }
  void run(const StateSpace& space, Evaluator& evaluator, uint64_t seed, Trace& trace) override;

 private:
  Options options_;
};

}  // namespace placement_opt
