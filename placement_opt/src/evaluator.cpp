#include "placement_opt/evaluator.h"

namespace placement_opt {

Score Evaluator::evaluate(const PlacementState& state) {
  const std::vector<Score> scores = evaluate(std::vector<PlacementState>{state});
  return scores.empty() ? Score{} : scores.front();
}

}  // namespace placement_opt
