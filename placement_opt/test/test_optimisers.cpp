#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <set>
#include <sqlite3.h>
#include <stdexcept>

#include "analytic_objective.h"
#include "placement_opt/batch_evaluator.h"
#include "placement_opt/evaluation_store.h"
#include "placement_opt/hill_climber.h"
#include "placement_opt/optimiser.h"
#include "wheelchair_hw/test_scratch_dir.h"

using namespace placement_opt;
using placement_opt::testing::analyticScore;

namespace {
StateSpace space1() {
  StateSpace::Options o;
  o.sensors = 1;
  return StateSpace(o, wheelchair_hw::WheelchairModel());
}

std::vector<std::string> keys(const Trace& t) {
  std::vector<std::string> out;
  for (const auto& s : t.steps()) out.push_back(s.state.key());
  return out;
}
}  // namespace

TEST(BatchEvaluator, BudgetCountsDistinctNewStatesAndCutsBatches) {
  int calls = 0;
  BatchEvaluator e([&](const PlacementState& s) { ++calls; return analyticScore(s); }, 3, 1);
  const StateSpace space = space1();
  std::mt19937_64 rng(1);
  std::vector<PlacementState> batch;
  for (int i = 0; i < 5; ++i) batch.push_back(space.random(rng));
  batch.insert(batch.begin() + 1, batch[0]);  // a repeat inside the batch costs nothing
  const auto scores = e.evaluate(batch);
  EXPECT_EQ(scores.size(), 4u);  // 3 new states (one of them twice): the 4th new one is over budget
  EXPECT_EQ(e.used(), 3u);
  EXPECT_EQ(calls, 3);
  EXPECT_TRUE(e.exhausted());
  EXPECT_EQ(e.evaluate(batch[0]).value, scores[0].value);  // cached states still served
  EXPECT_TRUE(e.evaluate(std::vector<PlacementState>{batch[5]}).empty());
}

namespace {
// n different random states of the space.
std::vector<PlacementState> distinctStates(const StateSpace& space, std::size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<PlacementState> out;
  std::set<std::string> seen;
  while (out.size() < n) {
    const PlacementState s = space.random(rng);
    if (seen.insert(s.key()).second) out.push_back(s);
  }
  return out;
}
}  // namespace

TEST(BatchEvaluator, StoppedItStartsNoFurtherEvaluationAndKeepsWhatItComputed) {
  const std::vector<PlacementState> batch = distinctStates(space1(), 6, 2);
  for (int workers : {1, 2}) {
    SCOPED_TRACE(workers);
    const std::string path = wheelchair_hw::testing::scratchDir() + "/stopped" + std::to_string(workers) + ".sqlite";
    EvaluationStore store(path, "{\"objective\": \"stopped\"}");
    std::atomic<bool> stop{false};
    std::atomic<int> calls{0};
    // The second evaluation asks for the stop (as the nodelet's unload would).
    BatchEvaluator e(
        [&](const PlacementState& s) {
          if (++calls == 2) stop = true;
          return analyticScore(s);
        },
        100, workers, &store);
    e.setStop(&stop);
    int listened = 0;
    e.setListener([&](const PlacementState&, const Score&, bool) { ++listened; });
    EXPECT_THROW(e.evaluate(batch), BatchEvaluator::Stopped);
    EXPECT_GE(calls, 2);
    EXPECT_LE(calls, workers + 1);  // those in hand finish, no new one starts
    EXPECT_EQ(e.computed(), static_cast<std::size_t>(calls));
    EXPECT_EQ(store.size(), static_cast<std::size_t>(calls));
    EXPECT_EQ(listened, 0);  // an unfinished batch gives no scores
    EXPECT_THROW(e.evaluate(batch[0]), BatchEvaluator::Stopped);
  }
}

TEST(BatchEvaluator, AStoreThatCannotWriteFailsInTheCallersThread) {
  // Another connection holds the file's write lock past the store's busy
  // timeout: put() throws in a worker; evaluate() rethrows it (a worker's
  // exception must not terminate the process), and works again afterwards.
  const std::vector<PlacementState> batch = distinctStates(space1(), 4, 3);
  const std::string path = wheelchair_hw::testing::scratchDir() + "/locked.sqlite";
  EvaluationStore store(path, "{\"objective\": \"locked\"}");
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN EXCLUSIVE", nullptr, nullptr, nullptr), SQLITE_OK);
  BatchEvaluator e(analyticScore, 100, 2, &store);
  try {
    e.evaluate(batch);
    ADD_FAILURE() << "evaluate() did not throw";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find(path), std::string::npos) << err.what();
  }
  ASSERT_EQ(sqlite3_exec(other, "ROLLBACK", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(other);
  EXPECT_EQ(e.evaluate(batch).size(), batch.size());
  EXPECT_EQ(store.size(), batch.size());
}

TEST(HillClimber, FindsTheKnownOptimum) {
  const StateSpace space = space1();
  BatchEvaluator e(analyticScore, 5000, 1);
  Trace t;
  HillClimber::Options o;
  o.restarts = 20;
  o.stop_after_restarts = true;
  HillClimber(o).run(space, e, 7, t);
  ASSERT_TRUE(t.hasBest());
  EXPECT_NEAR(t.best().sensors[0].s, 0.4, 1e-9);
  EXPECT_NEAR(t.best().sensors[0].yaw_deg, 0.0, 1e-9);
  EXPECT_NEAR(t.best().sensors[0].fov_deg, 120.0, 1e-9);
  EXPECT_EQ(t.runs().size(), 20u);
  // Every run ends in a local optimum: no neighbour is better.
  for (const Trace::Run& r : t.runs()) {
    for (const PlacementState& n : space.neighbours(r.end)) EXPECT_GE(analyticScore(n).value, r.end_score.value);
  }
}

TEST(HillClimber, SameTraceWhateverTheWorkers) {
  const StateSpace space = space1();
  BatchEvaluator one(analyticScore, 300, 1), four(analyticScore, 300, 4);
  Trace a, b;
  HillClimber().run(space, one, 3, a);
  HillClimber().run(space, four, 3, b);
  EXPECT_EQ(keys(a), keys(b));
  EXPECT_EQ(one.used(), 300u);
}

TEST(EvaluationStore, AResumedRunEndsWhereAnUninterruptedOneWould) {
  const StateSpace space = space1();
  const std::string dir = wheelchair_hw::testing::scratchDir();
  const std::string config = "{\"objective\": \"analytic\"}";
  Trace whole;
  {
    EvaluationStore store(dir + "/whole.sqlite", config);
    BatchEvaluator e(analyticScore, 200, 2, &store);
    HillClimber().run(space, e, 11, whole);
    EXPECT_EQ(store.size(), 200u);
  }
  // "Killed" after 70 evaluations, then started again with the full budget.
  {
    EvaluationStore store(dir + "/resumed.sqlite", config);
    BatchEvaluator e(analyticScore, 70, 2, &store);
    Trace partial;
    HillClimber().run(space, e, 11, partial);
  }
  EvaluationStore store(dir + "/resumed.sqlite", config);
  EXPECT_EQ(store.size(), 70u);
  int calls = 0;
  BatchEvaluator e([&](const PlacementState& s) { ++calls; return analyticScore(s); }, 200, 2, &store);
  Trace resumed;
  HillClimber().run(space, e, 11, resumed);
  EXPECT_EQ(keys(resumed), keys(whole));
  EXPECT_EQ(calls, 130);  // nothing lost, nothing repeated
  EXPECT_EQ(e.fromStore(), 70u);
  EXPECT_EQ(store.size(), 200u);
  // A store of another configuration is refused.
  EXPECT_THROW(EvaluationStore(dir + "/resumed.sqlite", "{\"objective\": \"other\"}"), std::runtime_error);
}

TEST(Optimiser, RegistryKnowsItsNames) {
  for (const std::string& n : Optimiser::names()) EXPECT_EQ(Optimiser::create(n)->name(), n);
  EXPECT_THROW(Optimiser::create("random_walk"), std::invalid_argument);
}

TEST(BatchEvaluator, AThrowingEvaluationIsStoredAsFailedAndTheRunGoesOn) {
  const StateSpace space = space1();
  const std::string path = wheelchair_hw::testing::scratchDir() + "/throwing.sqlite";
  // The objective throws for every state facing left of forward.
  auto objective = [](const PlacementState& s) {
    if (s.sensors[0].yaw_deg > 0.0) throw std::runtime_error("SLAM diverged");
    return analyticScore(s);
  };
  Trace t;
  {
    EvaluationStore store(path, "{\"objective\": \"throwing\"}");
    BatchEvaluator e(objective, 200, 2, &store);
    HillClimber().run(space, e, 5, t);
    EXPECT_EQ(e.used(), 200u);  // the run went on to its budget
  }
  std::size_t failed = 0;
  EvaluationStore store(path, "{\"objective\": \"throwing\"}");
  EXPECT_EQ(store.size(), 200u);
  for (const auto& row : store.all()) {
    if (row.score.ok) continue;
    ++failed;
    EXPECT_EQ(row.score.reason, "evaluation threw: SLAM diverged");
  }
  EXPECT_GT(failed, 0u);
  ASSERT_TRUE(t.hasBest());
  EXPECT_TRUE(t.bestScore().ok);
  EXPECT_LE(t.best().sensors[0].yaw_deg, 0.0);
}
