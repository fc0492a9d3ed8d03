#include "placement_opt/search_session.h"

#include <algorithm>
#include <limits>
#include <set>

namespace placement_opt {

double SearchSession::value(const Score& score) {
  return score.ok ? score.value : std::numeric_limits<double>::infinity();
}

std::vector<Score> SearchSession::evaluate(const std::vector<PlacementState>& states) {
  const std::size_t before = evaluator_.used();
  const std::vector<Score> scores = evaluator_.evaluate(states);
  const std::size_t after = evaluator_.used();
  // The budget used when each score arrived: one more for each state new to this run.
  std::size_t count = before;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const std::string key = states[i].key();
    if (asked_.emplace(key, scores[i]).second) ++count;
    trace_.record(std::min(count, after), states[i], scores[i]);
  }
  idle_calls_ = after > before ? 0 : idle_calls_ + 1;
  return scores;
}

const Score* SearchSession::find(const PlacementState& state) const {
  const auto it = asked_.find(state.key());
  return it == asked_.end() ? nullptr : &it->second;
}

bool SearchSession::freshRandom(const StateSpace& space, std::mt19937_64& rng, PlacementState& out,
                                const std::vector<std::string>& also_avoid, int tries) const {
  const std::set<std::string> avoid(also_avoid.begin(), also_avoid.end());
  for (int t = 0; t < tries; ++t) {
    PlacementState s = space.random(rng);
    const std::string key = s.key();
    if (!asked_.count(key) && !avoid.count(key)) {
      out = s;
      return true;
    }
  }
  return false;
}

}  // namespace placement_opt
