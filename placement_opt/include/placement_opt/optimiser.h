#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "placement_opt/evaluator.h"
#include "placement_opt/state_space.h"
#include "placement_opt/trace.h"
#include "wheelchair_hw/config_reader.h"

namespace placement_opt {

// A search over placements. Everything random comes from `seed`, and every
// decision depends only on scores, never on timing or on how the evaluator
// parallelises: the same seed and budget give the same trace.
class Optimiser {
 public:
  virtual ~Optimiser() = default;
  virtual std::string name() const = 0;
  // Reads the optimiser's own keys (its section of an optimisation config);
  // an unknown key or a bad value is a wheelchair_hw::ConfigError.
  virtual void configure(const wheelchair_hw::ConfigReader& reader) = 0;
  // Runs until the evaluator's budget is spent or the method has nothing left to try.
  virtual void run(const StateSpace& space, Evaluator& evaluator, uint64_t seed, Trace& trace) = 0;

  // "hill_climber", "simulated_annealing", "genetic", "tabu", "cma_es", ...;
  // throws std::invalid_argument listing the names.
  static std::unique_ptr<Optimiser> create(const std::string& name);
  static std::vector<std::string> names();
};

}  // namespace placement_opt
