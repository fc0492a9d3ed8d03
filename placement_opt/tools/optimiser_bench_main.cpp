// optimiser_bench: every registered optimiser at one evaluation budget over
// several seeds on the analytic objective (test/analytic_objective.h), with
// optional per-state noise, ROS-free. Prints per optimiser the median, min
// and max of the best value found and the evaluations it took to come within
// a tolerance of the optimum, then one JSON line.
//
//   optimiser_bench [--budget 500] [--seeds 5] [--first-seed 1] [--sensors 1]
//                   [--noise 0] [--noise-seed 1] [--tolerance 0.01]
//                   [--workers 1] [--optimisers a,b,...] [--set NAME.OPTION=VALUE ...]
//
// --set changes one field of an optimiser's Options (e.g. --set
// cma_es.population=12, --set genetic.population=24); it may be repeated.
//
// The noise is a fixed Gaussian offset per state (a hash of its key): like
// the SLAM objective with common random numbers, a state scores the same
// every time, and the landscape gets local minima at the grid's scale.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "analytic_objective.h"
#include "placement_opt/batch_evaluator.h"
#include "placement_opt/cma_es.h"
#include "placement_opt/genetic_algorithm.h"
#include "placement_opt/hill_climber.h"
#include "placement_opt/optimiser.h"
#include "placement_opt/simulated_annealing.h"
#include "placement_opt/tabu_search.h"
#include "placement_opt/state_space.h"

using namespace placement_opt;

namespace {
struct Config {
  std::size_t budget = 500;
  int seeds = 5;
  uint64_t first_seed = 1;
  int sensors = 1;
  double noise = 0.0;
  uint64_t noise_seed = 1;
  double tolerance = 0.01;
  int workers = 1;
  std::vector<std::string> optimisers;
  std::map<std::string, std::map<std::string, double>> settings;  // optimiser -> option -> value
};

// An optimiser with the --set options applied; throws std::invalid_argument on an unknown option.
std::unique_ptr<Optimiser> makeOptimiser(const std::string& name, const std::map<std::string, double>& set) {
  auto apply = [&](auto& options, const std::map<std::string, double*>& doubles,
                   const std::map<std::string, int*>& ints, const std::map<std::string, bool*>& bools) {
    for (const auto& kv : set) {
      if (doubles.count(kv.first)) {
        *doubles.at(kv.first) = kv.second;
      } else if (ints.count(kv.first)) {
        *ints.at(kv.first) = static_cast<int>(std::lround(kv.second));
      } else if (bools.count(kv.first)) {
        *bools.at(kv.first) = kv.second != 0.0;
      } else {
        throw std::invalid_argument("optimiser '" + name + "' has no option '" + kv.first + "'");
      }
    }
    return options;
  };
  if (name == "hill_climber") {
    HillClimber::Options o;
    return std::make_unique<HillClimber>(
        apply(o, {}, {{"restarts", &o.restarts}}, {{"stop_after_restarts", &o.stop_after_restarts}}));
  }
  if (name == "simulated_annealing") {
    SimulatedAnnealing::Options o;
    return std::make_unique<SimulatedAnnealing>(apply(
        o,
        {{"initial_acceptance", &o.initial_acceptance}, {"final_ratio", &o.final_ratio},
         {"reheat_ratio", &o.reheat_ratio}},
        {{"batch", &o.batch}, {"calibration_moves", &o.calibration_moves}, {"cycle_steps", &o.cycle_steps},
         {"stall_steps", &o.stall_steps}, {"reheats_per_restart", &o.reheats_per_restart}},
        {}));
  }
  if (name == "genetic") {
    GeneticAlgorithm::Options o;
    return std::make_unique<GeneticAlgorithm>(apply(
        o,
        {{"crossover_rate", &o.crossover_rate}, {"mutation_rate", &o.mutation_rate}, {"extra_step", &o.extra_step},
         {"gene_reset_rate", &o.gene_reset_rate}},
        {{"population", &o.population}, {"elites", &o.elites}, {"tournament", &o.tournament},
         {"clone_retries", &o.clone_retries}, {"stall_generations", &o.stall_generations}},
        {}));
  }
  if (name == "tabu") {
    TabuSearch::Options o;
    return std::make_unique<TabuSearch>(apply(
        o, {},
        {{"tenure", &o.tenure}, {"tenure_spread", &o.tenure_spread}, {"stall_steps", &o.stall_steps},
         {"sample", &o.sample}},
        {}));
  }
  if (name == "cma_es") {
    CmaEs::Options o;
    return std::make_unique<CmaEs>(apply(
        o, {{"initial_std", &o.initial_std}, {"margin", &o.margin}},
        {{"population", &o.population}, {"stall_generations", &o.stall_generations},
         {"idle_generations", &o.idle_generations}, {"max_population_doublings", &o.max_population_doublings}},
        {{"bipop", &o.bipop}}));
  }
  if (!set.empty()) throw std::invalid_argument("optimiser '" + name + "' takes no --set options here");
  return Optimiser::create(name);
}

void usage(const char* why) {
  std::cerr << "optimiser_bench: " << why << "\n"
            << "usage: optimiser_bench [--budget N] [--seeds N] [--first-seed N] [--sensors 1..4] [--noise SIGMA]\n"
            << "                       [--noise-seed N] [--tolerance FRACTION] [--workers N] [--optimisers a,b,...]\n";
  std::exit(2);
}

Config parse(int argc, char** argv) {
  Config c;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") usage("help");
    if (i + 1 >= argc) usage(("missing value after " + a).c_str());
    const std::string v = argv[++i];
    try {
      if (a == "--budget") c.budget = std::stoul(v);
      else if (a == "--seeds") c.seeds = std::stoi(v);
      else if (a == "--first-seed") c.first_seed = std::stoull(v);
      else if (a == "--sensors") c.sensors = std::stoi(v);
      else if (a == "--noise") c.noise = std::stod(v);
      else if (a == "--noise-seed") c.noise_seed = std::stoull(v);
      else if (a == "--tolerance") c.tolerance = std::stod(v);
      else if (a == "--workers") c.workers = std::stoi(v);
      else if (a == "--optimisers") {
        std::stringstream in(v);
        for (std::string name; std::getline(in, name, ',');) {
          if (!name.empty()) c.optimisers.push_back(name);
        }
      } else if (a == "--set") {
        const std::size_t dot = v.find('.'), eq = v.find('=');
        if (dot == std::string::npos || eq == std::string::npos || eq < dot) usage("--set wants NAME.OPTION=VALUE");
        c.settings[v.substr(0, dot)][v.substr(dot + 1, eq - dot - 1)] = std::stod(v.substr(eq + 1));
      } else {
        usage(("unknown option " + a).c_str());
      }
    } catch (const std::logic_error&) {
      usage(("bad value '" + v + "' for " + a).c_str());
    }
  }
  if (c.seeds < 1) usage("--seeds must be >= 1");
  if (c.sensors < 1 || c.sensors > 4) usage("--sensors must be 1 to 4");
  if (c.budget < 1) usage("--budget must be >= 1");
  if (c.optimisers.empty()) c.optimisers = Optimiser::names();
  for (const auto& s : c.settings) {
    if (std::find(c.optimisers.begin(), c.optimisers.end(), s.first) == c.optimisers.end()) {
      usage(("--set for '" + s.first + "', which is not among the optimisers run").c_str());
    }
  }
  return c;
}

// A fixed N(0, 1) per key: FNV-1a, then Box-Muller.
double keyGaussian(const std::string& key, uint64_t seed) {
  uint64_t h = 1469598103934665603ull ^ (seed * 0x9E3779B97F4A7C15ull);
  for (unsigned char ch : key) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  auto next = [&h]() {  // splitmix64
    uint64_t z = (h += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  const double u1 = (static_cast<double>(next() >> 11) + 0.5) / 9007199254740992.0;
  const double u2 = (static_cast<double>(next() >> 11) + 0.5) / 9007199254740992.0;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

// Every state of a space, by walking its neighbourhood graph from one state.
std::vector<PlacementState> enumerate(const StateSpace& space) {
  std::mt19937_64 rng(1);
  std::vector<PlacementState> out = {space.random(rng)};
  std::set<std::string> seen = {out.front().key()};
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (const PlacementState& n : space.neighbours(out[i])) {
      if (seen.insert(n.key()).second) out.push_back(n);
    }
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}
}  // namespace

int main(int argc, char** argv) {
  const Config cfg = parse(argc, argv);
  StateSpace::Options so;
  so.sensors = cfg.sensors;
  const wheelchair_hw::WheelchairModel model;
  const StateSpace space(so, model);
  auto objective = [&cfg](const PlacementState& s) {
    Score score = testing::analyticScore(s);
    if (cfg.noise > 0.0) {
      score.value += cfg.noise * keyGaussian(s.key(), cfg.noise_seed);
      score.per_seed = {score.value};
    }
    return score;
  };

  // The optimum: by enumeration for one sensor; for more, without noise, from
  // the objective's being a sum over sensors at distinct positions; else the
  // best any run finds.
  double optimum = std::numeric_limits<double>::infinity();
  std::string optimum_from = "enumeration";
  {
    StateSpace::Options one = so;
    one.sensors = 1;
    const StateSpace single(one, model);
    const std::vector<PlacementState> all = enumerate(single);
    if (cfg.sensors == 1) {
      for (const PlacementState& s : all) optimum = std::min(optimum, objective(s).value);
    } else if (cfg.noise == 0.0) {
      std::map<long long, double> best_at;  // perimeter slot -> best single-sensor value there
      for (const PlacementState& s : all) {
        const long long slot = std::llround(s.sensors[0].s * 1e6);
        const double v = objective(s).value;
        if (!best_at.count(slot) || v < best_at[slot]) best_at[slot] = v;
      }
      std::vector<double> v;
      for (const auto& b : best_at) v.push_back(b.second);
      std::sort(v.begin(), v.end());
      optimum = 0.0;
      for (int i = 0; i < cfg.sensors; ++i) optimum += v[i];
      optimum_from = "separable sum";
    } else {
      optimum_from = "best found";
    }
  }

  struct Result {
    std::vector<double> best;
    std::vector<double> to_tolerance;  // evaluations, NaN when not reached
    std::vector<std::size_t> used;
    double seconds = 0.0;
  };
  std::map<std::string, Result> results;
  std::map<std::string, std::vector<std::vector<std::pair<std::size_t, double>>>> curves;
  for (const std::string& name : cfg.optimisers) {
    Result& r = results[name];
    for (int k = 0; k < cfg.seeds; ++k) {
      const uint64_t seed = cfg.first_seed + k;
      std::unique_ptr<Optimiser> optimiser;
      try {
        const auto set = cfg.settings.find(name);
        optimiser = makeOptimiser(name, set == cfg.settings.end() ? std::map<std::string, double>() : set->second);
      } catch (const std::invalid_argument& e) {
        std::cerr << "optimiser_bench: " << e.what() << "\n";
        return 2;
      }
      BatchEvaluator evaluator(objective, cfg.budget, cfg.workers);
      std::vector<std::pair<std::size_t, double>> curve;  // (evaluations, best so far) at each improvement
      std::size_t count = 0;
      double best = std::numeric_limits<double>::infinity();
      evaluator.setListener([&](const PlacementState&, const Score& s, bool) {
        ++count;
        if (s.ok && s.value < best) {
          best = s.value;
          curve.push_back({count, best});
        }
      });
      Trace trace;
      const auto t0 = std::chrono::steady_clock::now();
      optimiser->run(space, evaluator, seed, trace);
      r.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      r.best.push_back(best);
      r.used.push_back(evaluator.used());
      curves[name].push_back(curve);
    }
  }
  if (optimum_from == "best found") {
    for (const auto& r : results) {
      for (double b : r.second.best) optimum = std::min(optimum, b);
    }
  }
  const double threshold = optimum + cfg.tolerance * std::fabs(optimum) + 1e-12;
  for (auto& r : results) {
    for (const auto& curve : curves[r.first]) {
      double at = std::numeric_limits<double>::quiet_NaN();
      for (const auto& c : curve) {
        if (c.second <= threshold) {
          at = static_cast<double>(c.first);
          break;
        }
      }
      r.second.to_tolerance.push_back(at);
    }
  }

  std::printf("optimiser_bench: budget %zu, %d seeds from %llu, %d sensor(s), noise %.3g, workers %d\n", cfg.budget,
              cfg.seeds, static_cast<unsigned long long>(cfg.first_seed), cfg.sensors, cfg.noise, cfg.workers);
  std::printf("optimum %.6g (%s); \"to %.3g%%\": evaluations until the best is within %.3g%% of it\n\n", optimum,
              optimum_from.c_str(), 100 * cfg.tolerance, 100 * cfg.tolerance);
  std::printf("%-20s %10s %10s %10s %8s %12s %8s %8s\n", "optimiser", "median", "min", "max", "reached",
              "median evals", "used", "seconds");
  std::ostringstream json;
  json << "{\"budget\": " << cfg.budget << ", \"seeds\": " << cfg.seeds << ", \"sensors\": " << cfg.sensors
       << ", \"noise\": " << number(cfg.noise) << ", \"optimum\": " << number(optimum) << ", \"optimum_from\": \""
       << optimum_from << "\", \"tolerance\": " << number(cfg.tolerance) << ", \"optimisers\": {";
  bool first = true;
  for (const std::string& name : cfg.optimisers) {
    const Result& r = results[name];
    std::vector<double> reached;
    for (double e : r.to_tolerance) {
      if (!std::isnan(e)) reached.push_back(e);
    }
    // The median evaluations to the tolerance counts a run that never got there as the budget + 1.
    std::vector<double> evals;
    for (double e : r.to_tolerance) evals.push_back(std::isnan(e) ? cfg.budget + 1.0 : e);
    const double med_evals = median(evals);
    const std::string med_text = med_evals > cfg.budget ? ">" + std::to_string(cfg.budget) : number(med_evals);
    std::printf("%-20s %10.5g %10.5g %10.5g %5zu/%-2d %12s %8.0f %8.3f\n", name.c_str(), median(r.best),
                *std::min_element(r.best.begin(), r.best.end()), *std::max_element(r.best.begin(), r.best.end()),
                reached.size(), cfg.seeds, med_text.c_str(),
                median(std::vector<double>(r.used.begin(), r.used.end())), r.seconds);
    json << (first ? "" : ", ") << "\"" << name << "\": {\"median\": " << number(median(r.best))
         << ", \"min\": " << number(*std::min_element(r.best.begin(), r.best.end()))
         << ", \"max\": " << number(*std::max_element(r.best.begin(), r.best.end())) << ", \"best\": [";
    for (std::size_t i = 0; i < r.best.size(); ++i) json << (i ? ", " : "") << number(r.best[i]);
    json << "], \"evals_to_tolerance\": [";
    for (std::size_t i = 0; i < r.to_tolerance.size(); ++i) json << (i ? ", " : "") << number(r.to_tolerance[i]);
    json << "], \"reached\": " << reached.size() << "}";
    first = false;
  }
  json << "}}";
  std::printf("\n%s\n", json.str().c_str());
  return 0;
}
