#include "placement_opt/tabu_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "placement_opt/search_session.h"

namespace placement_opt {

void TabuSearch::configure(const wheelchair_hw::ConfigReader& r) {
  r.allowOnly({"tenure", "tenure_spread", "stall_steps", "sample"});
  options_.tenure = r.integer("tenure", options_.tenure);
  options_.tenure_spread = r.integer("tenure_spread", options_.tenure_spread);
  options_.stall_steps = r.integer("stall_steps", options_.stall_steps);
  options_.sample = r.integer("sample", options_.sample);
  if (options_.tenure < 0) r.fail("tenure", "must be >= 0");
  if (options_.tenure_spread < 0) r.fail("tenure_spread", "must be >= 0");
  if (options_.stall_steps < 1) r.fail("stall_steps", "must be >= 1");
  if (options_.sample < 0) r.fail("sample", "must be >= 0 (0: every neighbour)");
}

namespace {
// A move's attribute: which variable it changed and the value it left.
struct Attribute {
  int variable = -1;  // 0 s, 1 yaw, 2 fov, 3 range, 4 z, 5 resolution
  long long from = 0, to = 0;  // values in 1e-6 units
};

long long quantum(double v) { return std::llround(v * 1e6); }

double field(const SensorGene& g, int variable) {
  switch (variable) {
    case 0: return g.s;
    case 1: return g.yaw_deg;
    case 2: return g.fov_deg;
    case 3: return g.range_m;
    case 4: return g.z_m;
    default: return g.beams_per_deg;
  }
}

// The attribute of the move from `a` to its neighbour `b` (states are
// canonical, so the moved sensor is the one gene that differs).
Attribute moveOf(const PlacementState& a, const PlacementState& b) {
  Attribute out;
  std::vector<SensorGene> left = a.sensors, arrived = b.sensors;
  for (auto it = left.begin(); it != left.end();) {
    const auto match = std::find(arrived.begin(), arrived.end(), *it);
    if (match != arrived.end()) {
      arrived.erase(match);
      it = left.erase(it);
    } else {
      ++it;
    }
  }
  if (left.size() != 1 || arrived.size() != 1) return out;
  for (int v = 0; v < 6; ++v) {
    if (quantum(field(left[0], v)) != quantum(field(arrived[0], v))) {
      out.variable = v;
      out.from = quantum(field(left[0], v));
      out.to = quantum(field(arrived[0], v));
      return out;
    }
  }
  return out;
}
}  // namespace

void TabuSearch::run(const StateSpace& space, Evaluator& evaluator, uint64_t seed, Trace& trace) {
  std::mt19937_64 rng(seed);
  SearchSession session(evaluator, trace);
  const Options& o = options_;
  struct Tabu {
    int variable;
    long long value;
    std::size_t until;  // step number it stays tabu before
  };

  double f_best = std::numeric_limits<double>::infinity();
  while (!session.exhausted() && !session.idle()) {
    PlacementState current;
    if (!session.freshRandom(space, rng, current)) return;
    const std::vector<Score> first = session.evaluate({current});
    if (first.empty()) return;
    double f_current = SearchSession::value(first.front());
    f_best = std::min(f_best, f_current);
    double f_walk = f_current;
    Trace::Run run;
    run.start = current;
    PlacementState walk_best = current;
    Score walk_best_score = first.front();
    std::vector<Tabu> tabu;
    int stalled = 0;
    bool out_of_budget = false;
    for (std::size_t step = 0; stalled < std::max(1, o.stall_steps); ++step) {
      if (session.idle()) break;
      std::vector<PlacementState> neighbourhood = space.neighbours(current);
      if (o.sample > 0 && neighbourhood.size() > static_cast<std::size_t>(o.sample)) {
        std::shuffle(neighbourhood.begin(), neighbourhood.end(), rng);
        neighbourhood.resize(o.sample);
      }
      if (neighbourhood.empty()) break;
      const std::vector<Score> scores = session.evaluate(neighbourhood);
      out_of_budget = scores.size() < neighbourhood.size();
      if (scores.empty()) break;
      // The best allowed move; failing that, the best move.
      std::size_t chosen = scores.size(), fallback = scores.size();
      Attribute chosen_move;
      for (std::size_t i = 0; i < scores.size(); ++i) {
        const double f = SearchSession::value(scores[i]);
        if (fallback == scores.size() || f < SearchSession::value(scores[fallback])) fallback = i;
        const Attribute m = moveOf(current, neighbourhood[i]);
        bool is_tabu = false;
        for (const Tabu& t : tabu) is_tabu = is_tabu || (t.until > step && t.variable == m.variable && t.value == m.to);
        if (is_tabu && !(f < f_best)) continue;  // aspiration: a new best is always allowed
        if (chosen == scores.size() || f < SearchSession::value(scores[chosen])) {
          chosen = i;
          chosen_move = m;
        }
      }
      if (chosen == scores.size()) {
        chosen = fallback;
        chosen_move = moveOf(current, neighbourhood[chosen]);
      }
      if (chosen_move.variable >= 0) {
        const int spread = std::max(0, o.tenure_spread);
        const int tenure = std::max(1, o.tenure) + std::uniform_int_distribution<int>(0, spread)(rng);
        tabu.push_back({chosen_move.variable, chosen_move.from, step + 1 + tenure});
      }
      tabu.erase(std::remove_if(tabu.begin(), tabu.end(), [&](const Tabu& t) { return t.until <= step + 1; }),
                 tabu.end());
      current = neighbourhood[chosen];
      f_current = SearchSession::value(scores[chosen]);
      ++run.moves;
      f_best = std::min(f_best, f_current);
      if (f_current < f_walk) {
        f_walk = f_current;
        walk_best = current;
        walk_best_score = scores[chosen];
        stalled = 0;
      } else {
        ++stalled;
      }
      if (out_of_budget) break;
    }
    run.end = walk_best;
    run.end_score = walk_best_score;
    trace.addRun(run);
    if (out_of_budget) return;
  }
}

}  // namespace placement_opt
