// Simulated annealing, the genetic algorithm, tabu search and CMA-ES on the
// analytic objective: each finds the known optimum, and each keeps the
// Optimiser contract (budget, determinism, workers, resume).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "analytic_objective.h"
#include "placement_opt/batch_evaluator.h"
#include "placement_opt/cma_es.h"
#include "placement_opt/evaluation_store.h"
#include "placement_opt/genetic_algorithm.h"
#include "placement_opt/optimiser.h"
#include "placement_opt/simulated_annealing.h"
#include "placement_opt/tabu_search.h"
#include "wheelchair_hw/test_scratch_dir.h"

using namespace placement_opt;
using placement_opt::testing::analyticScore;

namespace {
StateSpace space(int sensors) {
  StateSpace::Options o;
  o.sensors = sensors;
  return StateSpace(o, wheelchair_hw::WheelchairModel());
}

std::vector<std::string> keys(const Trace& t) {
  std::vector<std::string> out;
  for (const auto& s : t.steps()) out.push_back(s.state.key());
  return out;
}

Trace optimise(const std::string& name, const StateSpace& space, std::size_t budget, uint64_t seed,
               int workers = 1, std::size_t* used = nullptr) {
  BatchEvaluator e(analyticScore, budget, workers);
  Trace t;
  Optimiser::create(name)->run(space, e, seed, t);
  if (used) *used = e.used();
  return t;
}

// Within one grid step of (s, yaw, fov) = (s, 0, 120).
void expectNear(const SensorGene& g, double s) {
  EXPECT_LE(std::fabs(g.s - s), 0.1 + 1e-9);
  EXPECT_LE(std::fabs(g.yaw_deg), 10.0 + 1e-9);
  EXPECT_LE(std::fabs(g.fov_deg - 120.0), 10.0 + 1e-9);
}

class SearchOptimiser : public ::testing::TestWithParam<std::string> {};
}  // namespace

INSTANTIATE_TEST_SUITE_P(All, SearchOptimiser,
                         ::testing::Values("simulated_annealing", "genetic", "tabu", "cma_es"),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST_P(SearchOptimiser, FindsTheOptimumOfOneSensor) {
  const StateSpace s1 = space(1);
  for (uint64_t seed : {1, 2, 3}) {
    const Trace t = optimise(GetParam(), s1, 400, seed);
    ASSERT_TRUE(t.hasBest());
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + t.best().describe());
    expectNear(t.best().sensors[0], 0.4);
  }
}

TEST_P(SearchOptimiser, FindsTheOptimumOfTwoSensors) {
  // The sensors cannot share a position: the optimum is {0.4, 0.5}, both at
  // orientation 0 and FOV 120 (the objective is a sum over the sensors).
  const StateSpace s2 = space(2);
  for (uint64_t seed : {1, 2}) {
    const Trace t = optimise(GetParam(), s2, 1500, seed);
    ASSERT_TRUE(t.hasBest());
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + t.best().describe());
    const std::vector<SensorGene>& g = t.best().sensors;
    ASSERT_EQ(g.size(), 2u);
    expectNear(g[0], 0.4);
    expectNear(g[1], 0.5);
  }
}

TEST_P(SearchOptimiser, SameTraceWhateverTheWorkers) {
  for (int sensors : {1, 2}) {
    const StateSpace s = space(sensors);
    const Trace one = optimise(GetParam(), s, 300, 5, 1), four = optimise(GetParam(), s, 300, 5, 4);
    EXPECT_EQ(keys(one), keys(four)) << sensors << " sensor(s)";
    EXPECT_EQ(one.convergence(), four.convergence());
  }
}

TEST_P(SearchOptimiser, SpendsTheBudgetExactly) {
  const StateSpace s1 = space(1);
  for (std::size_t budget : {1, 7, 137, 500}) {
    std::atomic<int> calls{0};
    BatchEvaluator e([&](const PlacementState& p) { ++calls; return analyticScore(p); }, budget, 2);
    Trace t;
    Optimiser::create(GetParam())->run(s1, e, 9, t);
    EXPECT_EQ(e.used(), budget);
    EXPECT_EQ(calls, static_cast<int>(budget));
    ASSERT_FALSE(t.steps().empty());
    EXPECT_EQ(t.steps().back().evaluations, budget);
    const std::vector<std::string> k = keys(t);
    EXPECT_EQ(std::set<std::string>(k.begin(), k.end()).size(), budget);
    for (const auto& step : t.steps()) EXPECT_TRUE(s1.check(step.state).empty()) << step.state.describe();
  }
}

TEST_P(SearchOptimiser, DeterministicForASeed) {
  const StateSpace s2 = space(2);
  const Trace a = optimise(GetParam(), s2, 250, 42), b = optimise(GetParam(), s2, 250, 42),
              c = optimise(GetParam(), s2, 250, 43);
  EXPECT_EQ(keys(a), keys(b));
  EXPECT_EQ(a.runs().size(), b.runs().size());
  EXPECT_NE(keys(a), keys(c));
}

TEST_P(SearchOptimiser, AResumedRunEndsWhereAnUninterruptedOneWould) {
  const StateSpace s1 = space(1);
  const std::string dir = wheelchair_hw::testing::scratchDir();
  const std::string config = "{\"objective\": \"analytic\"}";
  Trace whole;
  {
    EvaluationStore store(dir + "/whole.sqlite", config);
    BatchEvaluator e(analyticScore, 200, 2, &store);
    Optimiser::create(GetParam())->run(s1, e, 11, whole);
  }
  {
    EvaluationStore store(dir + "/resumed.sqlite", config);
    BatchEvaluator e(analyticScore, 70, 2, &store);  // "killed" after 70 evaluations
    Trace partial;
    Optimiser::create(GetParam())->run(s1, e, 11, partial);
  }
  EvaluationStore store(dir + "/resumed.sqlite", config);
  std::atomic<int> calls{0};
  BatchEvaluator e([&](const PlacementState& s) { ++calls; return analyticScore(s); }, 200, 2, &store);
  Trace resumed;
  Optimiser::create(GetParam())->run(s1, e, 11, resumed);
  EXPECT_EQ(keys(resumed), keys(whole));
  EXPECT_EQ(calls, 130);
}

TEST_P(SearchOptimiser, StopsWhenTheSpaceIsSpent) {
  // Only the FOV is free: 15 states, fewer than the budget.
  StateSpace::Options o;
  o.free_s = false;
  o.free_yaw = false;
  const StateSpace tiny(o, wheelchair_hw::WheelchairModel());
  std::size_t used = 0;
  const Trace t = optimise(GetParam(), tiny, 100, 3, 1, &used);
  EXPECT_LE(used, 15u);
  ASSERT_TRUE(t.hasBest());
  EXPECT_NEAR(t.best().sensors[0].fov_deg, 120.0, 1e-9);
}

TEST_P(SearchOptimiser, FailedEvaluationsAreNeverTheBest) {
  // Half of the states fail (e.g. the SLAM diverged): they must not be chosen.
  const StateSpace s1 = space(1);
  BatchEvaluator e(
      [](const PlacementState& p) {
        Score s = analyticScore(p);
        if (std::llround(p.sensors[0].fov_deg / 10.0) % 2 == 0) {
          s.ok = false;
          s.value = -1.0;  // a broken value an optimiser must ignore
        }
        return s;
      },
      300, 1);
  Trace t;
  Optimiser::create(GetParam())->run(s1, e, 4, t);
  ASSERT_TRUE(t.hasBest());
  EXPECT_TRUE(t.bestScore().ok);
  EXPECT_EQ(e.used(), 300u);
}

TEST(GeneticAlgorithm, SpendsNoBudgetOnClones) {
  // Every state the GA asks for is new: its trace has no repeats.
  const StateSpace s1 = space(1);
  const Trace t = optimise("genetic", s1, 500, 8);
  const std::vector<std::string> k = keys(t);
  EXPECT_EQ(std::set<std::string>(k.begin(), k.end()).size(), k.size());
  EXPECT_GE(t.runs().size(), 500u / 16u);  // one run per generation
}

TEST(TabuSearch, KeepsMovingPastALocalOptimum) {
  // Every walk ends on a stall: at least `stall_steps` moves, most of them uphill.
  const StateSpace s1 = space(1);
  TabuSearch::Options o;
  o.stall_steps = 6;
  BatchEvaluator e(analyticScore, 600, 1);
  Trace t;
  TabuSearch(o).run(s1, e, 2, t);
  ASSERT_GE(t.runs().size(), 2u);
  for (std::size_t i = 0; i + 1 < t.runs().size(); ++i) EXPECT_GE(t.runs()[i].moves, 6u);
}

TEST(SimulatedAnnealing, BatchSizeIsAnAlgorithmParameter) {
  // Other batch sizes are other algorithms (other traces), each still independent of the workers.
  const StateSpace s1 = space(1);
  SimulatedAnnealing::Options o;
  o.batch = 1;
  BatchEvaluator a(analyticScore, 200, 1), b(analyticScore, 200, 3), c(analyticScore, 200, 1);
  Trace ta, tb, tc;
  SimulatedAnnealing(o).run(s1, a, 6, ta);
  SimulatedAnnealing(o).run(s1, b, 6, tb);
  SimulatedAnnealing().run(s1, c, 6, tc);
  EXPECT_EQ(keys(ta), keys(tb));
  EXPECT_NE(keys(ta), keys(tc));
}

TEST(CmaEs, TheMarginKeepsItSearchingAfterConvergence) {
  // With restarts and the margin it spends any budget, and every run reports where it ended.
  const StateSpace s1 = space(1);
  CmaEs::Options o;
  o.bipop = false;
  BatchEvaluator e(analyticScore, 800, 1);
  Trace t;
  CmaEs(o).run(s1, e, 3, t);
  EXPECT_EQ(e.used(), 800u);
  EXPECT_GE(t.runs().size(), 2u);
  for (const Trace::Run& r : t.runs()) EXPECT_TRUE(s1.check(r.end).empty());
}
