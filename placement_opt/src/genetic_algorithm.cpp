#include "placement_opt/genetic_algorithm.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <set>

#include "placement_opt/search_session.h"

namespace placement_opt {

void GeneticAlgorithm::configure(const wheelchair_hw::ConfigReader& r) {
  r.allowOnly({"population", "elites", "tournament", "crossover_rate", "mutation_rate", "extra_step", "gene_reset_rate", "clone_retries", "stall_generations"});
  options_.population = r.integer("population", options_.population);
  options_.elites = r.integer("elites", options_.elites);
  options_.tournament = r.integer("tournament", options_.tournament);
  options_.crossover_rate = r.number("crossover_rate", options_.crossover_rate);
  options_.mutation_rate = r.number("mutation_rate", options_.mutation_rate);
  options_.extra_step = r.number("extra_step", options_.extra_step);
  options_.gene_reset_rate = r.number("gene_reset_rate", options_.gene_reset_rate);
  options_.clone_retries = r.integer("clone_retries", options_.clone_retries);
  options_.stall_generations = r.integer("stall_generations", options_.stall_generations);
  if (options_.population < 2) r.fail("population", "must be >= 2");
  if (options_.elites < 0 || options_.elites >= options_.population) r.fail("elites", "must be in [0, population)");
  if (options_.tournament < 1) r.fail("tournament", "must be >= 1");
  if (!(options_.crossover_rate >= 0.0 && options_.crossover_rate <= 1.0)) r.fail("crossover_rate", "must be in [0, 1]");
  if (!(options_.mutation_rate >= 0.0 && options_.mutation_rate <= 1.0)) r.fail("mutation_rate", "must be in [0, 1]");
  if (!(options_.extra_step >= 0.0 && options_.extra_step < 1.0)) r.fail("extra_step", "must be in [0, 1)");
  if (!(options_.gene_reset_rate >= 0.0 && options_.gene_reset_rate <= 1.0)) r.fail("gene_reset_rate", "must be in [0, 1]");
  if (options_.clone_retries < 0) r.fail("clone_retries", "must be >= 0");
  if (options_.stall_generations < 1) r.fail("stall_generations", "must be >= 1");
}

namespace {
struct Member {
  PlacementState state;
  Score score;
  double value = std::numeric_limits<double>::infinity();
};

// Distance between perimeter coordinates, round the closed perimeter.
double perimeterDistance(double a, double b, double length) {
  double d = std::fabs(std::fmod(a - b, length));
  return std::min(d, length - d);
}

// The order of b's sensors that puts each next to a's sensor nearest round the perimeter.
std::vector<SensorGene> matchSensors(const PlacementState& a, const PlacementState& b, double length) {
  std::vector<std::size_t> perm(b.sensors.size()), best;
  std::iota(perm.begin(), perm.end(), 0);
  double best_cost = std::numeric_limits<double>::infinity();
  do {
    double cost = 0.0;
    for (std::size_t i = 0; i < perm.size() && i < a.sensors.size(); ++i) {
      cost += perimeterDistance(a.sensors[i].s, b.sensors[perm[i]].s, length);
    }
    if (cost < best_cost - 1e-12) {
      best_cost = cost;
      best = perm;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  std::vector<SensorGene> out;
  for (std::size_t k : best) out.push_back(b.sensors[k]);
  return out;
}
}  // namespace

void GeneticAlgorithm::run(const StateSpace& space, Evaluator& evaluator, uint64_t seed, Trace& trace) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  SearchSession session(evaluator, trace);
  const Options& o = options_;
  const int population = std::max(2, o.population);
  const int elites = std::min(population - 1, std::max(0, o.elites));
  const double length = space.model().perimeter.length();

  auto randomNeighbour = [&](PlacementState& s) {
    const std::vector<PlacementState> n = space.neighbours(s);
    if (n.empty()) return false;
    s = n[std::uniform_int_distribution<std::size_t>(0, n.size() - 1)(rng)];
    return true;
  };
  // New states as one batch; false when the budget ran out in it.
  auto evaluateAll = [&](const std::vector<PlacementState>& states, std::vector<Member>& out) {
    const std::vector<Score> scores = session.evaluate(states);
    for (std::size_t i = 0; i < scores.size(); ++i) {
      out.push_back({states[i], scores[i], SearchSession::value(scores[i])});
    }
    return scores.size() == states.size();
  };
  auto byValue = [](const Member& a, const Member& b) { return a.value < b.value; };
  auto randomBatch = [&](std::size_t n) {
    std::vector<PlacementState> batch;
    std::vector<std::string> keys;
    for (std::size_t i = 0; i < n; ++i) {
      PlacementState s;
      if (!session.freshRandom(space, rng, s, keys)) break;
      keys.push_back(s.key());
      batch.push_back(s);
    }
    return batch;
  };

  std::vector<Member> members;
  const std::vector<PlacementState> initial = randomBatch(population);
  if (initial.empty()) return;
  const bool complete = evaluateAll(initial, members);
  std::stable_sort(members.begin(), members.end(), byValue);
  double f_best = members.empty() ? std::numeric_limits<double>::infinity() : members.front().value;
  int stalled = 0;
  std::size_t generation = 0;
  auto addRun = [&](const PlacementState& start) {
    Trace::Run run;
    run.start = start;
    run.end = members.front().state;
    run.end_score = members.front().score;
    run.moves = generation;
    trace.addRun(run);
  };
  if (!members.empty()) addRun(members.front().state);
  if (!complete) return;

  auto tournament = [&]() -> const Member& {
    std::size_t winner = members.size();
    for (int k = 0; k < std::max(1, o.tournament); ++k) {
      const std::size_t i = std::uniform_int_distribution<std::size_t>(0, members.size() - 1)(rng);
      if (winner == members.size() || members[i].value < members[winner].value ||
          (members[i].value == members[winner].value && i < winner)) {
        winner = i;
      }
    }
    return members[winner];
  };

  while (!session.exhausted() && !session.idle()) {
    ++generation;
    const std::size_t wanted = static_cast<std::size_t>(population - elites);
    std::vector<PlacementState> children;
    if (stalled >= std::max(1, o.stall_generations)) {
      children = randomBatch(wanted);  // a fresh start round the elites
      stalled = 0;
    } else {
      std::set<std::string> in_batch;
      for (std::size_t c = 0; c < wanted; ++c) {
        const Member& a = tournament();
        const Member& b = tournament();
        PlacementState child = a.state;
        if (uniform(rng) < o.crossover_rate) {
          const std::vector<SensorGene> matched = matchSensors(a.state, b.state, length);
          for (std::size_t i = 0; i < child.sensors.size() && i < matched.size(); ++i) {
            SensorGene& g = child.sensors[i];
            const SensorGene& h = matched[i];
            if (uniform(rng) < 0.5) g.s = h.s;
            if (uniform(rng) < 0.5) g.yaw_deg = h.yaw_deg;
            if (uniform(rng) < 0.5) g.fov_deg = h.fov_deg;
            if (uniform(rng) < 0.5) g.range_m = h.range_m;
            if (uniform(rng) < 0.5) g.z_m = h.z_m;
            if (uniform(rng) < 0.5) g.beams_per_deg = h.beams_per_deg;
          }
          child = space.snap(child);
          if (!space.check(child).empty()) child = a.state;  // e.g. two sensors at one position
        }
        for (std::size_t i = 0; i < child.sensors.size(); ++i) {
          if (uniform(rng) >= o.gene_reset_rate) continue;
          PlacementState reset = child;
          reset.sensors[i] = space.random(rng).sensors.front();
          reset = space.snap(reset);
          if (space.check(reset).empty()) child = reset;
        }
        if (uniform(rng) < o.mutation_rate) {
          randomNeighbour(child);
          while (uniform(rng) < o.extra_step) randomNeighbour(child);
        }
        for (int r = 0; r < o.clone_retries && (session.asked(child) || in_batch.count(child.key())); ++r) {
          if (!randomNeighbour(child)) break;
        }
        if (session.asked(child) || in_batch.count(child.key())) {
          const std::vector<std::string> avoid(in_batch.begin(), in_batch.end());
          if (!session.freshRandom(space, rng, child, avoid)) continue;
        }
        in_batch.insert(child.key());
        children.push_back(child);
      }
    }
    if (children.empty()) break;  // not one new state to be found: the space is spent

    std::vector<Member> next(members.begin(), members.begin() + std::min<std::size_t>(elites, members.size()));
    const bool full = evaluateAll(children, next);
    // Too few children (the space ran short of new states): the next best parents fill up.
    for (std::size_t i = elites; next.size() < static_cast<std::size_t>(population) && i < members.size(); ++i) {
      next.push_back(members[i]);
    }
    members.swap(next);
    std::stable_sort(members.begin(), members.end(), byValue);
    if (members.front().value < f_best) {
      f_best = members.front().value;
      stalled = 0;
    } else {
      ++stalled;
    }
    addRun(children.front());
    if (!full) break;
  }
}

}  // namespace placement_opt
