// OptimisationRun: the whole optimisation on the real simulator and SLAM,
// with a short circuit and small budgets.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "placement_opt/evaluation_store.h"
#include "placement_opt/optimisation_run.h"
#include "placement_opt/sim_slam_objective.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/sensor_config.h"
#include "wheelchair_hw/test_scratch_dir.h"

using namespace placement_opt;

namespace {

std::string scratch(const std::string& name) {
  static const std::string dir = wheelchair_hw::testing::scratchDir();
  return dir + "/" + name;
}

// 4 m back and forth in the small room: about a second of simulated SLAM per evaluation.
std::string shortCircuit() {
  static const std::string path = [] {
    const std::string p = scratch("short_circuit.yaml");
    std::ofstream(p) << "type: back_and_forth\nfrom: [-2.0, 0.0]\nto: [2.0, 0.0]\nlaps: 1\n";
    return p;
  }();
  return path;
}

std::string configText(int budget, const std::string& optimiser = "{name: hill_climber, restarts: 1, seed: 3}",
                       int repeats = 1) {
  std::ostringstream s;
  s << "description: test\n"
       "space:\n  sensors: 1\n  fov: {fixed: 180}\n  range: {fixed: 20}\n"
       "objective:\n  worlds: [small_room]\n  circuits: ["
    << shortCircuit() << "]\n  repeats: " << repeats
    << "\n"
       "optimiser: "
    << optimiser << "\nbudget: " << budget << "\nthreshold: 13\n";
  return s.str();
}

OptimiseConfig config(int budget, const std::string& optimiser = "{name: hill_climber, restarts: 1, seed: 3}",
                      int repeats = 1) {
  return OptimiseConfig::parse(configText(budget, optimiser, repeats), scratch("optimisation.yaml"));
}

OptimisationRun::Options options(const std::string& dir, int workers = 1) {
  OptimisationRun::Options o;
  o.out_dir = scratch(dir);
  o.workers = workers;
  return o;
}

// The (state, value) sequence an optimiser saw.
std::vector<std::pair<std::string, double>> sequence(const OptimisationRun& run) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& r : run.results()) {
    for (const auto& s : r.trace.steps()) out.emplace_back(s.state.key(), s.score.value);
  }
  return out;
}

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(OptimisationRun, WritesEveryEvaluationTheBestAsSensorsAndUrdfAndTheSummary) {
  OptimisationRun run(config(6), options("basic"));
  std::size_t calls = 0, last_used = 0;
  EXPECT_TRUE(run.run([&](const OptimisationRun::Progress& p) {
    ++calls;
    EXPECT_GE(p.used, last_used);
    EXPECT_LE(p.used, 6u);
    EXPECT_EQ(p.budget, 6u);
    last_used = p.used;
  }));
  EXPECT_EQ(calls, 6u);  // one call per distinct new state
  run.finish();
  const std::string dir = scratch("basic");
  const auto csv = lines(dir + "/evaluations.csv");
  ASSERT_EQ(csv.size(), 7u);  // header + 6
  EXPECT_EQ(csv[0].substr(0, 33), "optimiser,order,evaluations,state");
  EXPECT_NE(csv[1].find("hill_climber,1,1,"), std::string::npos);

  PlacementState best;
  Score score;
  ASSERT_TRUE(run.best(best, score));
  for (const auto& step : run.results()[0].trace.steps()) {
    if (step.score.ok) {
      EXPECT_LE(score.value, step.score.value);
    }
  }
  // best.yaml is a sensor file describing the best state.
  const auto mounts = wheelchair_hw::SensorConfig::load(dir + "/best.yaml", run.config().objective.model);
  ASSERT_EQ(mounts.size(), 1u);
  const StateSpace space(run.config().space, run.config().objective.model);
  const auto expected = space.mounts(best, run.config().objective.sensor);
  EXPECT_NEAR(mounts[0].x, expected[0].x, 1e-3);
  EXPECT_NEAR(mounts[0].yaw, expected[0].yaw, 1e-3);
  EXPECT_NE(readAll(dir + "/best.urdf").find("<robot"), std::string::npos);
  const std::string summary = readAll(dir + "/summary.json");
  EXPECT_NE(summary.find("\"best\": {"), std::string::npos);
  EXPECT_NE(summary.find("\"baseline\": {\"name\": \"Intellwheels two RPLidars\""), std::string::npos);
  EXPECT_EQ(lines(dir + "/runs.csv").size(), 2u);  // one restart
  EXPECT_GE(lines(dir + "/convergence.csv").size(), 2u);
  EXPECT_TRUE(std::ifstream(dir + "/best.png").good());
  EXPECT_TRUE(std::ifstream(dir + "/best_map.yaml").good());
}

TEST(OptimisationRun, ResultsDoNotDependOnTheWorkers) {
  OptimisationRun one(config(6), options("workers1", 1));
  OptimisationRun two(config(6), options("workers2", 2));
  ASSERT_TRUE(one.run(nullptr));
  ASSERT_TRUE(two.run(nullptr));
  EXPECT_EQ(sequence(one), sequence(two));
  EXPECT_EQ(sequence(one).size() >= 6, true);
}

TEST(OptimisationRun, StoppedAndStartedAgainItLosesAndRepeatsNothing) {
  OptimisationRun whole(config(6), options("whole"));
  ASSERT_TRUE(whole.run(nullptr));

  // Stopped during the first batch: what that batch computed is kept.
  std::size_t kept = 0;
  {
    OptimisationRun first(config(6), options("stopped"));
    EXPECT_FALSE(first.run([&](const OptimisationRun::Progress& p) {
      if (p.used == 2) first.stop();
    }));
    kept = first.results()[0].computed;
    EXPECT_GE(kept, 2u);
    EXPECT_LT(kept, 6u);
  }
  OptimisationRun again(config(6), options("stopped"));
  ASSERT_TRUE(again.run(nullptr));
  EXPECT_EQ(again.results()[0].from_store, kept);
  EXPECT_EQ(again.results()[0].computed, 6u - kept);
  EXPECT_EQ(sequence(again), sequence(whole));
}

// As when the nodelet is unloaded before its thread has started the run.
TEST(OptimisationRun, StoppedBeforeItStartsItEvaluatesNothing) {
  OptimisationRun run(config(6), options("stopped_before"));
  run.stop();
  int scores = 0;
  EXPECT_FALSE(run.run([&](const OptimisationRun::Progress&) { ++scores; }));
  EXPECT_EQ(scores, 0);
  EXPECT_TRUE(run.results().empty());
}

TEST(OptimisationRun, KilledWithSigkillItResumesWithNothingLostOrRepeated) {
  const int budget = 6;
  OptimisationRun whole(config(budget), options("kill_reference"));
  ASSERT_TRUE(whole.run(nullptr));

  const OptimisationRun::Options o = options("killed");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    OptimisationRun run(config(budget), o);
    run.run(nullptr);
    _exit(0);
  }
  // Kill it once two evaluations are committed.
  const SimSlamObjective objective(config(budget).objective);
  std::size_t rows = 0;
  for (int i = 0; i < 600 && rows < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!std::ifstream(o.out_dir + "/evaluations.sqlite").good()) continue;
    try {
      rows = EvaluationStore(o.out_dir + "/evaluations.sqlite", objective.configJson()).size();
    } catch (const std::exception&) {
      rows = 0;  // being created
    }
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child finished before it was killed";
  const std::size_t kept = EvaluationStore(o.out_dir + "/evaluations.sqlite", objective.configJson()).size();
  ASSERT_GE(kept, 2u);
  ASSERT_LT(kept, static_cast<std::size_t>(budget));

  OptimisationRun again(config(budget), o);
  ASSERT_TRUE(again.run(nullptr));
  EXPECT_EQ(again.results()[0].from_store, kept);
  EXPECT_EQ(again.results()[0].computed, budget - kept);
  EXPECT_EQ(sequence(again), sequence(whole));
  EXPECT_EQ(EvaluationStore(o.out_dir + "/evaluations.sqlite", objective.configJson()).size(),
            static_cast<std::size_t>(budget));
}

TEST(OptimisationRun, RefusesAStoreOfAnotherConfigurationAndBadOptimiserKeys) {
  {
    OptimisationRun run(config(2), options("other_config"));
    ASSERT_TRUE(run.run(nullptr));
  }
  try {
    OptimisationRun run(config(2, "{name: hill_climber, restarts: 1}", 2), options("other_config"));
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("evaluations.sqlite"), std::string::npos) << e.what();
  }
  try {
    OptimisationRun run(config(2, "{name: hill_climber, restart: 5}"), options("bad_key"));
    FAIL() << "expected a ConfigError";
  } catch (const wheelchair_hw::ConfigError& e) {
    EXPECT_EQ(e.key(), "optimiser.restart");
  }
  try {
    OptimisationRun run(config(2, "{name: tabu, sample: -1}"), options("bad_value"));
    FAIL() << "expected a ConfigError";
  } catch (const wheelchair_hw::ConfigError& e) {
    EXPECT_EQ(e.key(), "optimiser.sample");
  }
}

TEST(OptimiseConfig, RejectsBadInputNamingTheKey) {
  auto key = [](const std::string& text) {
    try {
      OptimiseConfig::parse(text, "bad.yaml");
    } catch (const wheelchair_hw::ConfigError& e) {
      return e.key();
    }
    return std::string("no error");
  };
  EXPECT_EQ(key("budget: 0\n"), "budget");
  EXPECT_EQ(key("space: {sensors: 0}\n"), "space.sensors");
  EXPECT_EQ(key("space: {fov: {min: 120, max: 40}}\n"), "space.fov.min");
  EXPECT_EQ(key("space: {forbidden: [[0, 3.22]]}\n"), "space");
  EXPECT_EQ(key("spaec: {}\n"), "spaec");
  EXPECT_EQ(key("optimiser: {name: simplex}\n"), "optimiser.name");
  EXPECT_EQ(key("objective: {repeats: 0}\n"), "objective.repeats");
}

TEST(OptimiseConfig, ShipsUseCasesOneToSix) {
  for (int k = 1; k <= 6; ++k) {
    const std::string file = std::string(PLACEMENT_CONFIG_DIR) + "/use_case_" + std::to_string(k) + ".yaml";
    const OptimiseConfig c = OptimiseConfig::load(file);
    EXPECT_EQ(c.space.sensors, k % 2 == 0 ? 2 : 1) << file;
    ASSERT_EQ(c.optimisers.size(), 1u);
    EXPECT_EQ(c.optimisers[0].name, "hill_climber");
    OptimisationRun::Options o = options("use_case_" + std::to_string(k));
    OptimisationRun run(c, o);  // the optimiser's keys are valid
    EXPECT_GE(run.budget(), 60u);
  }
}
