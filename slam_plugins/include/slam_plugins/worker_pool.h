#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace slam_plugins {

// A fixed set of worker threads that run the iterations of a loop
// (parallel for). The calling thread works too, so WorkerPool(1) starts no
// thread and runs every loop inline. Iterations are handed out one at a time
// in index order; which thread runs which iteration is not defined, so the
// iterations must be independent (write only their own outputs) for results
// not to depend on the thread count.
//
// run() is not re-entrant and must be called from one thread at a time. An
// exception thrown by an iteration is rethrown by run() (the first one; the
// loop stops handing out iterations).
class WorkerPool {
 public:
  explicit WorkerPool(int threads = 1);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls body(i) for every i in [0, n) and returns when all are done.
  void run(std::size_t n, const std::function<void(std::size_t)>& body);

 private:
  void work();
  // Runs iterations of the current loop until none is left; `lock` holds mutex_.
  void drain(std::unique_lock<std::mutex>& lock);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t)>* body_ = nullptr;
  std::size_t n_ = 0, next_ = 0, finished_ = 0;
  uint64_t generation_ = 0;
  int busy_ = 0;  // workers inside the current loop
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace slam_plugins
