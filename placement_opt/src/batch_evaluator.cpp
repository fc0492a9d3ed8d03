#include "placement_opt/batch_evaluator.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace placement_opt {

BatchEvaluator::BatchEvaluator(Objective objective, std::size_t budget, int workers, EvaluationStore* store)
    : objective_(std::move(objective)), budget_(budget), workers_(std::max(1, workers)), store_(store) {}

bool BatchEvaluator::known(const PlacementState& state) const {
  const std::string key = state.key();
  Score ignored;
  return cache_.count(key) || (store_ && store_->find(key, ignored));
}

std::vector<Score> BatchEvaluator::evaluate(const std::vector<PlacementState>& states) {
  auto stopped = [this] { return stop_ && *stop_; };
  if (stopped()) throw Stopped();
  // Which states this call serves: in order, up to the first new one that the budget cannot pay for.
  std::vector<std::string> keys;
  std::vector<std::size_t> to_compute;  // indices into states
  std::set<std::string> new_here;
  std::size_t served = 0;
  std::size_t used = requested_.size();
  for (; served < states.size(); ++served) {
    const std::string key = states[served].key();
    const bool counted = requested_.count(key) || new_here.count(key);
    if (!counted) {
      if (used >= budget_) break;
      ++used;
      new_here.insert(key);
      Score stored;
      if (!cache_.count(key) && !(store_ && store_->find(key, stored))) to_compute.push_back(served);
    }
    keys.push_back(key);
  }

  // The new states, over the workers; each result is stored as soon as it is known.
  std::vector<Score> computed(to_compute.size());
  std::atomic<std::size_t> next{0};
  // A store that fails (a full disk, a broken file) stops every worker; the
  // error is rethrown here, in the caller's thread, not left to kill a worker's.
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    for (std::size_t k; !stopped() && !failed && (k = next.fetch_add(1)) < to_compute.size();) {
      Score s;
      try {
        s = objective_(states[to_compute[k]]);
      } catch (const std::exception& e) {
        s = Score();
        s.reason = std::string("evaluation threw: ") + e.what();
      }
      try {
        if (store_) store_->put(keys[to_compute[k]], s);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        failed = true;
        return;
      }
      computed[k] = s;
    }
  };
  const int threads = static_cast<int>(std::min<std::size_t>(workers_, to_compute.size()));
  if (threads <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work);
    for (std::thread& t : pool) t.join();
  }
  if (failure) std::rethrow_exception(failure);
  // Every index taken was computed; a stop leaves the ones after them.
  const std::size_t done = std::min(next.load(), to_compute.size());
  for (std::size_t k = 0; k < done; ++k) cache_[keys[to_compute[k]]] = computed[k];
  computed_ += done;
  if (done < to_compute.size()) throw Stopped();

  std::vector<Score> out;
  out.reserve(served);
  for (std::size_t i = 0; i < served; ++i) {
    const std::string& key = keys[i];
    const bool first_time = !requested_.count(key);
    Score s;
    bool from_store = false;
    const auto it = cache_.find(key);
    if (it != cache_.end()) {
      s = it->second;
    } else {
      store_->find(key, s);
      cache_[key] = s;
      from_store = true;
      ++from_store_;
    }
    if (first_time) {
      requested_.insert(key);
      if (listener_) listener_(states[i], s, from_store);
      if (stopped()) throw Stopped();
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace placement_opt
