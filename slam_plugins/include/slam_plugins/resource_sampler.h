#pragma once

#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "wheelchair_hw/json_object.h"

namespace slam_plugins {

// One reading of ResourceSampler.
struct ResourceSample {
  double t_s = 0.0;          // since start() (s)
  double cpu_percent = 0.0;  // CPU time over wall time since the previous sample, % of one core
  double rss_mb = 0.0;       // resident set size (MB = 2^20 bytes, as psrecord)
};

// Samples a process's CPU use and memory at a fixed period in a background
// thread, as the dissertation did with psrecord; Linux /proc only, no ROS.
//
// CPU: utime + stime of /proc/<pid>/stat (all threads), its increase over
// the wall-time increase between two samples: 100 % = one core busy, two
// busy cores read 200 %. RSS: the resident pages of /proc/<pid>/statm.
// The first sample is taken one period after start(); stop() adds a last
// one for the part period since the previous (when longer than 1 ms). When
// the process goes away, sampling ends and targetExited() says so.
class ResourceSampler {
 public:
  struct Options {
    double period_s = 0.5;
    pid_t pid = 0;  // 0: this process
  };

  ResourceSampler() : ResourceSampler(Options()) {}
  explicit ResourceSampler(Options options);
  ~ResourceSampler();  // stops
  ResourceSampler(const ResourceSampler&) = delete;
  ResourceSampler& operator=(const ResourceSampler&) = delete;

  // Clears earlier samples and starts the thread; throws std::runtime_error
  // naming the /proc file if the process cannot be read (no such pid).
  void start();
  // Joins the thread; does nothing when not running.
  void stop();
  bool running() const { return running_; }
  bool targetExited() const { return target_exited_; }

  std::vector<ResourceSample> samples() const;
  // The largest sampled RSS (MB); 0 with no samples.
  double peakRssMb() const;
  // CPU time over wall time from start() to the last sample, % of one core
  // (a time-weighted mean of the samples); 0 with no samples.
  double meanCpuPercent() const;

  // "# resource_sampler v1 pid=<pid> period_s=<p>" then "t_s,cpu_percent,rss_mb" and one
  // line per sample.
  std::string csv() const;
  // Writes csv() atomically.
  void writeCsv(const std::string& path) const;
  // {"samples", "duration_s", "mean_cpu_percent", "peak_rss_mb"}
  wheelchair_hw::JsonObject summaryJson() const;

  // One reading of /proc/<pid> (0: self): CPU seconds used (user + system)
  // and RSS in MB; false when the files cannot be read or parsed.
  static bool readProc(pid_t pid, double& cpu_seconds, double& rss_mb);

 private:
  void run();
  void sample(std::chrono::steady_clock::time_point now);

  Options options_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> target_exited_{false};
  bool stop_requested_ = false;
  std::vector<ResourceSample> samples_;
  std::chrono::steady_clock::time_point start_time_, last_time_;
  double start_cpu_ = 0.0, last_cpu_ = 0.0;
};

}  // namespace slam_plugins
