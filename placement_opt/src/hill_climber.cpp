#include "placement_opt/hill_climber.h"

#include <random>

namespace placement_opt {

void HillClimber::configure(const wheelchair_hw::ConfigReader& r) {
  r.allowOnly({"restarts", "stop_after_restarts"});
  options_.restarts = r.integer("restarts", options_.restarts);
  options_.stop_after_restarts = r.boolean("stop_after_restarts", options_.stop_after_restarts);
  if (options_.restarts < 1) r.fail("restarts", "must be >= 1");
}

void HillClimber::run(const StateSpace& space, Evaluator& evaluator, uint64_t seed, Trace& trace) {
  std::mt19937_64 rng(seed);
  for (int restart = 0;; ++restart) {
    if (evaluator.exhausted()) return;
    if (options_.stop_after_restarts && restart >= options_.restarts) return;
    Trace::Run run;
    PlacementState state = space.random(rng);
    run.start = state;
    const std::vector<Score> first = evaluator.evaluate(std::vector<PlacementState>{state});
    if (first.empty()) return;  // the budget ran out
    Score best = first.front();
    trace.record(evaluator.used(), state, best);
    while (true) {
      const std::vector<PlacementState> neighbourhood = space.neighbours(state);
      const std::vector<Score> scores = evaluator.evaluate(neighbourhood);
      const double before = best.value;
      PlacementState next = state;
      for (std::size_t i = 0; i < scores.size(); ++i) {
        trace.record(evaluator.used(), neighbourhood[i], scores[i]);
        // Steepest descent: the best strictly improving neighbour, first in order on ties.
        if (scores[i].ok && scores[i].value < best.value) {
          best = scores[i];
          next = neighbourhood[i];
        }
      }
      if (scores.size() < neighbourhood.size()) {
        // The budget ran out inside the neighbourhood: this run ends unfinished.
        run.end = next;
        run.end_score = best;
        trace.addRun(run);
        return;
      }
      if (!(best.value < before)) break;  // a local optimum
      state = next;
      ++run.moves;
    }
    run.end = state;
    run.end_score = best;
    trace.addRun(run);
  }
}

}  // namespace placement_opt
