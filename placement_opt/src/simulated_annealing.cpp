#include "placement_opt/simulated_annealing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "placement_opt/search_session.h"

namespace placement_opt {

void SimulatedAnnealing::configure(const wheelchair_hw::ConfigReader& r) {
  r.allowOnly({"batch", "initial_acceptance", "calibration_moves", "final_ratio", "cycle_steps", "stall_steps", "reheat_ratio", "reheats_per_restart"});
  options_.batch = r.integer("batch", options_.batch);
  options_.initial_acceptance = r.number("initial_acceptance", options_.initial_acceptance);
  options_.calibration_moves = r.integer("calibration_moves", options_.calibration_moves);
  options_.final_ratio = r.number("final_ratio", options_.final_ratio);
  options_.cycle_steps = r.integer("cycle_steps", options_.cycle_steps);
  options_.stall_steps = r.integer("stall_steps", options_.stall_steps);
  options_.reheat_ratio = r.number("reheat_ratio", options_.reheat_ratio);
  options_.reheats_per_restart = r.integer("reheats_per_restart", options_.reheats_per_restart);
  if (options_.batch < 1) r.fail("batch", "must be >= 1");
  if (!(options_.initial_acceptance > 0.0 && options_.initial_acceptance < 1.0)) r.fail("initial_acceptance", "must be in (0, 1)");
  if (options_.calibration_moves < 1) r.fail("calibration_moves", "must be >= 1");
  if (!(options_.final_ratio > 0.0 && options_.final_ratio < 1.0)) r.fail("final_ratio", "must be in (0, 1)");
  if (options_.cycle_steps < 1) r.fail("cycle_steps", "must be >= 1");
  if (options_.stall_steps < 1) r.fail("stall_steps", "must be >= 1");
  if (!(options_.reheat_ratio > 0.0 && options_.reheat_ratio <= 1.0)) r.fail("reheat_ratio", "must be in (0, 1]");
  if (options_.reheats_per_restart < 0) r.fail("reheats_per_restart", "must be >= 0");
}

void SimulatedAnnealing::run(const StateSpace& space, Evaluator& evaluator, uint64_t seed, Trace& trace) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  SearchSession session(evaluator, trace);
  const Options& o = options_;
  const std::size_t max_batch = static_cast<std::size_t>(std::max(1, o.batch));
  // The recent acceptances (1) and rejections (0), for the batch size.
  std::vector<int> recent;
  std::size_t recent_next = 0;
  auto note = [&](bool accepted) {
    if (recent.size() < 20) {
      recent.push_back(accepted);
    } else {
      recent[recent_next] = accepted;
      recent_next = (recent_next + 1) % recent.size();
    }
  };
  const double final_ratio = std::min(0.999, std::max(1e-12, o.final_ratio));
  const double cooling = std::pow(final_ratio, 1.0 / std::max(1, o.cycle_steps));

  PlacementState current, best;
  double f_current = 0.0, f_best = std::numeric_limits<double>::infinity();
  Trace::Run run;
  bool run_open = false;
  // Starts a walk at a new random state; false when there is none or no budget.
  auto start = [&]() {
    PlacementState s;
    if (!session.freshRandom(space, rng, s)) return false;
    const std::vector<Score> first = session.evaluate({s});
    if (first.empty()) return false;
    current = s;
    f_current = SearchSession::value(first.front());
    if (f_current < f_best) {
      f_best = f_current;
      best = current;
    }
    run = Trace::Run();
    run.start = current;
    run_open = true;
    return true;
  };
  auto endRun = [&]() {
    if (!run_open) return;
    run_open = false;
    run.end = current;
    if (const Score* s = session.find(current)) run.end_score = *s;
    trace.addRun(run);
  };
  if (!start()) return;

  std::vector<double> uphill;  // calibration
  double t0 = 0.0, t = 0.0;    // 0: not calibrated yet (descend only)
  int rejected = 0, cycles_without_best = 0;
  double best_at_cycle_start = f_best;

  while (!session.exhausted() && !session.idle()) {
    // About one accepted move per batch: 1 / the recent acceptance rate, at most `batch`.
    std::size_t batch = max_batch;
    if (!recent.empty()) {
      const double rate = std::accumulate(recent.begin(), recent.end(), 0.0) / recent.size();
      if (rate > 0.0) batch = std::min(max_batch, static_cast<std::size_t>(std::max(1.0, std::round(1.0 / rate))));
    }
    std::vector<PlacementState> proposals = space.neighbours(current);
    std::shuffle(proposals.begin(), proposals.end(), rng);
    if (proposals.size() > batch) proposals.resize(batch);
    const std::vector<Score> scores = proposals.empty() ? std::vector<Score>() : session.evaluate(proposals);
    for (std::size_t i = 0; i < scores.size(); ++i) {
      const double f = SearchSession::value(scores[i]);
      const double delta = f - f_current;
      const double u = uniform(rng);
      if (t0 == 0.0 && delta > 0.0 && std::isfinite(delta)) uphill.push_back(delta);
      const bool accept = delta <= 0.0 || (t > 0.0 && std::isfinite(delta) && u < std::exp(-delta / t));
      if (t0 > 0.0) t *= cooling;
      note(accept);
      if (!accept) {
        ++rejected;
        continue;
      }
      rejected = 0;
      current = proposals[i];
      f_current = f;
      ++run.moves;
      if (f < f_best) {
        f_best = f;
        best = current;
      }
      break;
    }
    if (scores.size() < proposals.size()) break;  // the budget ran out inside the batch

    if (t0 == 0.0) {
      // Calibrate once enough uphill moves are known (or the descent is stuck with some).
      const bool stuck = rejected >= o.stall_steps || proposals.empty();
      if (static_cast<int>(uphill.size()) >= std::max(1, o.calibration_moves) || (stuck && !uphill.empty())) {
        std::vector<double> d = uphill;
        std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
        const double p = std::min(0.99, std::max(0.01, o.initial_acceptance));
        t0 = t = d[d.size() / 2] / -std::log(p);
        rejected = 0;
      } else if (stuck) {
        endRun();
        if (!start()) break;
        rejected = 0;
      }
      continue;
    }

    const bool cycle_over = t <= t0 * final_ratio || rejected >= o.stall_steps || proposals.empty();
    if (!cycle_over) continue;
    endRun();
    cycles_without_best = f_best < best_at_cycle_start ? 0 : cycles_without_best + 1;
    best_at_cycle_start = f_best;
    rejected = 0;
    if (cycles_without_best >= std::max(1, o.reheats_per_restart)) {
      cycles_without_best = 0;
      if (!start()) break;
      t = t0;
    } else {
      // Reheat from the best state.
      current = best;
      f_current = f_best;
      run = Trace::Run();
      run.start = current;
      run_open = true;
      t = t0 * std::min(1.0, std::max(final_ratio, o.reheat_ratio));
    }
  }
  endRun();
}

}  // namespace placement_opt
