#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "placement_opt/optimise_config.h"
#include "placement_opt/placement_state.h"
#include "placement_opt/score.h"
#include "placement_opt/trace.h"

namespace placement_opt {

class EvaluationStore;

// One optimisation as the `optimise` tool and the Optimiser nodelet run it:
// the config's optimisers one after the other, each with the whole budget,
// all evaluations going through one SQLite store in the output folder
// (DIR/evaluations.sqlite), so that a run killed at any moment and started
// again on the same folder resumes with nothing lost or repeated. The files
// it writes into DIR (finish()):
//   evaluations.csv   every evaluation: optimiser, order, budget used, state, score
//   runs.csv          each optimiser's runs (hill-climber restarts, ...) and their ends
//   convergence.csv   best value so far after each improvement, per optimiser
//   best.yaml         the best configuration as a sensor file (wheelchair_hw::SensorConfig)
//   best.urdf         the chair with those sensors
//   best_map.pgm/.yaml, best_slam.tum, best_truth.tum, best.png (and worst_*):
//                     the SLAM map and paths of the best and worst configurations
//   summary.json      the figures the report shows
// Results do not depend on the number of workers.
class OptimisationRun {
 public:
  struct Options {
    std::string out_dir;
    std::size_t budget = 0;  // 0: the config's
    int workers = 1;
  };
  struct Progress {
    std::string optimiser;
    std::size_t optimiser_index = 0, optimiser_count = 1;
    std::size_t used = 0, budget = 0;  // of this optimiser
    std::size_t computed = 0, from_store = 0;  // of this optimiser, so far
    double elapsed_s = 0.0;
    double eta_s = -1.0;  // < 0: unknown
    bool has_best = false;
    double best_value = 0.0;
    PlacementState best;
  };
  using ProgressListener = std::function<void(const Progress&)>;

  struct OptimiserResult {
    std::string name;
    uint64_t seed = 1;
    Trace trace;
    std::size_t computed = 0, from_store = 0;
    double wall_s = 0.0;
  };

  // Throws wheelchair_hw::ConfigError (bad optimiser keys, worlds, ...) or
  // std::runtime_error (an output folder that cannot be used, a store made
  // for another configuration).
  OptimisationRun(const OptimiseConfig& config, const Options& options);
  ~OptimisationRun();

  // Runs every optimiser; listener (may be empty) is called from this thread
  // after each new score. Returns false when stop() interrupted it (the store
  // keeps everything; run again to resume).
  bool run(const ProgressListener& listener);
  // Asks run() to return early, from any thread: once the evaluations in hand
  // are done, or at once when run() has not started yet. It stays stopped.
  void stop() { stop_ = true; }
  // Writes the output files above (also after an interrupted run).
  void finish();

  const std::vector<OptimiserResult>& results() const { return results_; }
  // Over all optimisers; false if nothing succeeded.
  bool best(PlacementState& state, Score& score) const;
  const OptimiseConfig& config() const { return config_; }
  std::size_t budget() const { return budget_; }
  std::string storePath() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  OptimiseConfig config_;
  Options options_;
  std::size_t budget_ = 0;
  std::atomic<bool> stop_{false};
  std::vector<OptimiserResult> results_;
};

}  // namespace placement_opt
