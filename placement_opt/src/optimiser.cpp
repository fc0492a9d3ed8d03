#include "placement_opt/optimiser.h"

#include <functional>
#include <stdexcept>
#include <utility>

#include "placement_opt/cma_es.h"
#include "placement_opt/genetic_algorithm.h"
#include "placement_opt/hill_climber.h"
#include "placement_opt/simulated_annealing.h"
#include "placement_opt/tabu_search.h"

namespace placement_opt {

namespace {
using Factory = std::function<std::unique_ptr<Optimiser>()>;

// Every optimiser, by name.
const std::vector<std::pair<std::string, Factory>>& optimisers() {
  static const std::vector<std::pair<std::string, Factory>> kOptimisers = {
      {"hill_climber", [] { return std::unique_ptr<Optimiser>(new HillClimber()); }},
      {"simulated_annealing", [] { return std::unique_ptr<Optimiser>(new SimulatedAnnealing()); }},
      {"genetic", [] { return std::unique_ptr<Optimiser>(new GeneticAlgorithm()); }},
      {"tabu", [] { return std::unique_ptr<Optimiser>(new TabuSearch()); }},
      {"cma_es", [] { return std::unique_ptr<Optimiser>(new CmaEs()); }},
  };
  return kOptimisers;
}
}  // namespace

std::unique_ptr<Optimiser> Optimiser::create(const std::string& name) {
  for (const auto& o : optimisers()) {
    if (o.first == name) return o.second();
  }
  std::string list;
  for (const auto& o : optimisers()) list += (list.empty() ? "" : ", ") + o.first;
  throw std::invalid_argument("unknown optimiser '" + name + "' (known: " + list + ")");
}

std::vector<std::string> Optimiser::names() {
  std::vector<std::string> out;
  for (const auto& o : optimisers()) out.push_back(o.first);
  return out;
}

}  // namespace placement_opt
