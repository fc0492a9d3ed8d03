#include "slam_plugins/resource_sampler.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "wheelchair_hw/atomic_file.h"

namespace slam_plugins {

namespace {

std::string procPath(pid_t pid, const char* file) {
  return "/proc/" + (pid == 0 ? std::string("self") : std::to_string(pid)) + "/" + file;
}

}  // namespace

bool ResourceSampler::readProc(pid_t pid, double& cpu_seconds, double& rss_mb) {
  std::string stat;
  {
    std::ifstream in(procPath(pid, "stat"));
    if (!in || !std::getline(in, stat)) return false;
  }
  // "pid (comm) state ppid ...": comm may hold spaces and parentheses, so
  // count fields from the last ')'. utime and stime are fields 14 and 15.
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return false;
  std::istringstream fields(stat.substr(close + 1));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15; ++i) {
    if (!(fields >> field)) return false;
    if (i == 14) utime = std::strtoull(field.c_str(), nullptr, 10);
    if (i == 15) stime = std::strtoull(field.c_str(), nullptr, 10);
  }
  unsigned long long size_pages = 0, resident_pages = 0;
  {
    std::ifstream in(procPath(pid, "statm"));
    if (!(in >> size_pages >> resident_pages)) return false;
  }
  static const double ticks = static_cast<double>(::sysconf(_SC_CLK_TCK));
  static const double page = static_cast<double>(::sysconf(_SC_PAGESIZE));
  cpu_seconds = static_cast<double>(utime + stime) / ticks;
  rss_mb = static_cast<double>(resident_pages) * page / (1024.0 * 1024.0);
  return true;
}

ResourceSampler::ResourceSampler(Options options) : options_(options) {
  if (!(options_.period_s > 0.0)) throw std::invalid_argument("ResourceSampler: period_s must be positive");
}

ResourceSampler::~ResourceSampler() { stop(); }

void ResourceSampler::start() {
  stop();
  double cpu = 0.0, rss = 0.0;
  if (!readProc(options_.pid, cpu, rss)) {
    throw std::runtime_error("ResourceSampler: cannot read " + procPath(options_.pid, "stat") + " and statm");
  }
  std::lock_guard<std::mutex> lock(mutex_);
  samples_.clear();
  stop_requested_ = false;
  target_exited_ = false;
  start_time_ = last_time_ = std::chrono::steady_clock::now();
  start_cpu_ = last_cpu_ = cpu;
  running_ = true;
  thread_ = std::thread(&ResourceSampler::run, this);
}

void ResourceSampler::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!thread_.joinable()) return;
    stop_requested_ = true;
  }
  wake_.notify_all();
  thread_.join();
  // The part period since the last sample.
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (!target_exited_ && std::chrono::duration<double>(now - last_time_).count() > 1e-3) sample(now);
  running_ = false;
}

void ResourceSampler::run() {
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(options_.period_s));
  std::unique_lock<std::mutex> lock(mutex_);
  auto next = start_time_ + period;
  while (!stop_requested_) {
    if (wake_.wait_until(lock, next, [this] { return stop_requested_; })) break;
    sample(std::chrono::steady_clock::now());
    if (target_exited_) break;
    next += period;
  }
}

// Called with mutex_ held.
void ResourceSampler::sample(std::chrono::steady_clock::time_point now) {
  double cpu = 0.0, rss = 0.0;
  if (!readProc(options_.pid, cpu, rss)) {
    target_exited_ = true;
    return;
  }
  const double dt = std::chrono::duration<double>(now - last_time_).count();
  ResourceSample s;
  s.t_s = std::chrono::duration<double>(now - start_time_).count();
  s.cpu_percent = dt > 0.0 ? 100.0 * (cpu - last_cpu_) / dt : 0.0;
  s.rss_mb = rss;
  samples_.push_back(s);
  last_time_ = now;
  last_cpu_ = cpu;
}

std::vector<ResourceSample> ResourceSampler::samples() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return samples_;
}

double ResourceSampler::peakRssMb() const {
  std::lock_guard<std::mutex> lock(mutex_);
  double peak = 0.0;
  for (const auto& s : samples_) peak = std::max(peak, s.rss_mb);
  return peak;
}

double ResourceSampler::meanCpuPercent() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (samples_.empty()) return 0.0;
  const double wall = std::chrono::duration<double>(last_time_ - start_time_).count();
  return wall > 0.0 ? 100.0 * (last_cpu_ - start_cpu_) / wall : 0.0;
}

std::string ResourceSampler::csv() const {
  const std::vector<ResourceSample> copy = samples();
  char line[128];
  std::snprintf(line, sizeof(line), "# resource_sampler v1 pid=%d period_s=%g\n",
                static_cast<int>(options_.pid == 0 ? ::getpid() : options_.pid), options_.period_s);
  std::string out = line;
  out += "t_s,cpu_percent,rss_mb\n";
  for (const auto& s : copy) {
    std::snprintf(line, sizeof(line), "%.3f,%.2f,%.3f\n", s.t_s, s.cpu_percent, s.rss_mb);
    out += line;
  }
  return out;
}

void ResourceSampler::writeCsv(const std::string& path) const { wheelchair_hw::AtomicFile::write(path, csv()); }

wheelchair_hw::JsonObject ResourceSampler::summaryJson() const {
  const std::vector<ResourceSample> copy = samples();
  wheelchair_hw::JsonObject j;
  j.add("samples", static_cast<uint64_t>(copy.size()))
      .add("duration_s", copy.empty() ? 0.0 : copy.back().t_s)
      .add("mean_cpu_percent", meanCpuPercent())
      .add("peak_rss_mb", peakRssMb());
  return j;
}

}  // namespace slam_plugins
