#pragma once

#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <unordered_map>

#include "placement_opt/evaluation_store.h"
#include "placement_opt/evaluator.h"

namespace placement_opt {

// The Evaluator optimisers use: a thread-safe objective, a budget, worker
// threads for the new states of a batch, and the store (optional) so that
// results survive and a resumed run gets them back for free.
//
// The budget counts the distinct states this run has asked for that were not
// known to it yet. A resumed run asks for the same states in the same order,
// finds them in the store and counts them the same way, so it ends exactly
// where an uninterrupted run would have.
class BatchEvaluator : public Evaluator {
 public:
  using Objective = std::function<Score(const PlacementState&)>;
  // Called after every score that costs budget (from the calling thread, in batch order).
  using Listener = std::function<void(const PlacementState&, const Score&, bool from_store)>;
  // What evaluate() throws once the stop flag is set.
  struct Stopped : std::exception {
    const char* what() const noexcept override { return "stopped"; }
  };

  BatchEvaluator(Objective objective, std::size_t budget, int workers, EvaluationStore* store = nullptr);

  std::vector<Score> evaluate(const std::vector<PlacementState>& states) override;
  using Evaluator::evaluate;
  std::size_t used() const override { return requested_.size(); }
  std::size_t budget() const override { return budget_; }
  bool known(const PlacementState& state) const override;

  void setListener(Listener listener) { listener_ = std::move(listener); }
  // Once *stop is true (set from any thread), evaluate() starts no further
  // evaluation and throws Stopped: the workers finish the ones they are on,
  // which go to the store, and the rest of the batch is left.
  void setStop(const std::atomic<bool>* stop) { stop_ = stop; }
  std::size_t computed() const { return computed_; }       // evaluated by this process
  std::size_t fromStore() const { return from_store_; }    // found in the store

 private:
  Objective objective_;
  std::size_t budget_;
  int workers_;
  EvaluationStore* store_;
  Listener listener_;
  const std::atomic<bool>* stop_ = nullptr;
  std::set<std::string> requested_;
  std::unordered_map<std::string, Score> cache_;
  std::size_t computed_ = 0, from_store_ = 0;
};

}  // namespace placement_opt
