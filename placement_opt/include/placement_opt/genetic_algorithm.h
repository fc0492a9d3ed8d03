#pragma once

#include "placement_opt/optimiser.h"

namespace placement_opt {

// A generational genetic algorithm with elitism. Each generation's children
// are evaluated as one batch of `population - elites` states.
//
// - Selection: tournaments of `tournament` members (the lowest value wins).
// - Crossover (with probability `crossover_rate`): the sensors of a set have
//   no order, so the second parent's sensors are first matched to the first
//   parent's by perimeter position (the pairing with the least total distance
//   round the perimeter); then each variable of each matched pair comes from
//   either parent with probability 1/2. snap() puts the child on the grids
//   (and its orientation into its side's limits).
// - Mutation: with probability `mutation_rate` one random neighbour step
//   (Table 4.2), and each further one with probability `extra_step`; each
//   sensor is redrawn at random with probability `gene_reset_rate`.
// - No clones: a child this run has evaluated already, or that is already in
//   the batch, takes further random neighbour steps (up to `clone_retries`),
//   then is replaced by a random new state, so the budget buys new states.
// - After `stall_generations` generations without a new best, all but the
//   elites are replaced by random new states.
class GeneticAlgorithm : public Optimiser {
 public:
  struct Options {
    int population = 16;
    int elites = 2;            // the best of a generation carried over unchanged
    int tournament = 3;
    double crossover_rate = 0.9;
    double mutation_rate = 0.6;
    double extra_step = 0.4;   // probability of each further mutation step
    double gene_reset_rate = 0.05;
    int clone_retries = 20;
    int stall_generations = 8;
  };
  GeneticAlgorithm() = default;
  explicit GeneticAlgorithm(const Options& options) : options_(options) {}
  std::string name() const override { return "genetic"; }
  void configure(const wheelchair_hw::ConfigReader& reader) override;
  const Options& options() const { return options_; }
  void run(const StateSpace& space, Evaluator& evaluator, uint64_t seed, Trace& trace) override;

 private:
  Options options_;
};

}  // namespace placement_opt
