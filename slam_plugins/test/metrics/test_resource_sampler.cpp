// ResourceSampler on this process and on a child.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "slam_plugins/resource_sampler.h"
#include "wheelchair_hw/test_scratch_dir.h"

using slam_plugins::ResourceSampler;

namespace {

void busyFor(double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  volatile double x = 0;
  while (std::chrono::steady_clock::now() < end) {
    for (int i = 0; i < 1000; ++i) x = x + 1e-9 * i;
  }
}

double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST(ResourceSampler, ReadsThisProcess) {
  double cpu = -1, rss = -1;
  ASSERT_TRUE(ResourceSampler::readProc(0, cpu, rss));
  EXPECT_GE(cpu, 0.0);
  EXPECT_GT(rss, 1.0);
  EXPECT_FALSE(ResourceSampler::readProc(999999999, cpu, rss));
}

TEST(ResourceSampler, SamplesCpuAndMemoryOfABusyProcess) {
  ResourceSampler::Options o;
  o.period_s = 0.1;
  ResourceSampler s(o);
  const double cpu0 = processCpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  s.start();
  EXPECT_TRUE(s.running());
  busyFor(0.35);
  std::vector<char> block(96u << 20);  // 96 MB, touched so that it is resident
  std::memset(block.data(), 1, block.size());
  busyFor(0.35);
  s.stop();
  // What the process really got (a loaded machine gives a busy loop less than a core).
  const double got_percent = 100.0 * (processCpuSeconds() - cpu0) / since(t0);
  EXPECT_FALSE(s.running());
  const auto samples = s.samples();
  ASSERT_GE(samples.size(), 5u);
  for (std::size_t i = 1; i < samples.size(); ++i) EXPECT_GT(samples[i].t_s, samples[i - 1].t_s);
  EXPECT_NEAR(samples.back().t_s, 0.7, 0.3);
  // One thread busy: the sampler sees the share of a core it really got.
  EXPECT_NEAR(s.meanCpuPercent(), got_percent, 25.0);
  EXPECT_GT(got_percent, 10.0);
  EXPECT_GT(s.peakRssMb() - samples.front().rss_mb, 80.0);
  EXPECT_FALSE(s.targetExited());

  const std::string csv = s.csv();
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("# resource_sampler v1 pid=", 0), 0u) << line;
  std::getline(lines, line);
  EXPECT_EQ(line, "t_s,cpu_percent,rss_mb");
  std::size_t rows = 0;
  while (std::getline(lines, line)) ++rows;
  EXPECT_EQ(rows, samples.size());

  const std::string path = wheelchair_hw::testing::scratchDir() + "/resources.csv";
  s.writeCsv(path);
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), csv);
  const std::string j = s.summaryJson().str();
  EXPECT_NE(j.find("\"peak_rss_mb\": "), std::string::npos) << j;
  EXPECT_NE(j.find("\"mean_cpu_percent\": "), std::string::npos) << j;
}

TEST(ResourceSampler, RestartClearsAndStopIsIdempotent) {
  ResourceSampler::Options o;
  o.period_s = 0.05;
  ResourceSampler s(o);
  s.stop();  // not started: nothing happens
  s.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(120));
  s.stop();
  s.stop();
  const std::size_t first = s.samples().size();
  EXPECT_GE(first, 2u);
  s.start();
  s.stop();
  EXPECT_LE(s.samples().size(), 1u);
  // An idle process: far below one core.
  s.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  s.stop();
  EXPECT_LT(s.meanCpuPercent(), 50.0);
}

TEST(ResourceSampler, FollowsAnotherProcessUntilItExits) {
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    busyFor(0.3);
    ::_exit(0);
  }
  ResourceSampler::Options o;
  o.period_s = 0.05;
  o.pid = child;
  ResourceSampler s(o);
  s.start();
  int status = 0;
  rusage usage{};
  ::wait4(child, &status, 0, &usage);  // reaped: /proc/<child> goes away
  const double lived = since(t0);
  const double got_percent = 100.0 *
                             (usage.ru_utime.tv_sec + 1e-6 * usage.ru_utime.tv_usec + usage.ru_stime.tv_sec +
                              1e-6 * usage.ru_stime.tv_usec) /
                             lived;
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_TRUE(s.targetExited());
  s.stop();
  const auto samples = s.samples();
  ASSERT_GE(samples.size(), 3u);
  EXPECT_LT(samples.back().t_s, 0.45);
  EXPECT_NEAR(s.meanCpuPercent(), got_percent, 30.0);
  EXPECT_GT(got_percent, 10.0);
}

TEST(ResourceSampler, NoSuchProcess) {
  ResourceSampler::Options o;
  o.pid = 999999999;
  ResourceSampler s(o);
  EXPECT_THROW(s.start(), std::runtime_error);
  o.period_s = 0;
  EXPECT_THROW(ResourceSampler bad(o), std::invalid_argument);
}
