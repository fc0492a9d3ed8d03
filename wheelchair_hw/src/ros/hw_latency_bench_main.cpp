// hw_latency_bench: from the last byte of a revolution on the serial line to the
// LaserScan delivered by the Hw nodelet. The nodelet is loaded into this process
// (as into a nodelet manager) on a fake RPLidar on a pseudo-terminal, and the
// scans are taken by a subscriber here, the way the Slam nodelet takes them.
// Needs a ROS master. Prints one JSON line.
//
//   hw_latency_bench [--scans N] [--mode standard|express|dense|ultra] [--rate-hz R]
#include <nodelet/loader.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "wheelchair_hw/fake_rplidar.h"
#include "wheelchair_hw/usage_error.h"

namespace {

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Arguments {
  int scans = 200;
  std::string mode = "standard";
  double rate_hz = 10.0;
};

Arguments parse(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) throw wheelchair_hw::UsageError(k + ": needs a value");
    const std::string v = argv[++i];
    if (k == "--scans") {
      a.scans = std::atoi(v.c_str());
      if (a.scans < 10) throw wheelchair_hw::UsageError("--scans: must be >= 10");
    } else if (k == "--mode") {
      if (v != "standard" && v != "express" && v != "dense" && v != "ultra") {
        throw wheelchair_hw::UsageError("--mode: standard, express, dense or ultra");
      }
      a.mode = v;
    } else if (k == "--rate-hz") {
      a.rate_hz = std::atof(v.c_str());
      if (!(a.rate_hz >= 1.0 && a.rate_hz <= 20.0)) throw wheelchair_hw::UsageError("--rate-hz: in [1, 20]");
    } else {
      throw wheelchair_hw::UsageError("unknown option " + k);
    }
  }
  return a;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * (v.size() - 1) + 0.5)];
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "hw_latency_bench", ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  Arguments args;
  try {
    args = parse(argc, argv);
  } catch (const wheelchair_hw::UsageError& e) {
    std::fprintf(stderr, "hw_latency_bench: %s\n", e.what());
    return 2;
  }
  if (!ros::master::check()) {
    std::fprintf(stderr, "hw_latency_bench: no ROS master at %s (start roscore)\n", ros::master::getURI().c_str());
    return 2;
  }

  std::mutex mutex;
  std::vector<double> starts;    // fake: the bytes closing a revolution written (steady s)
  std::vector<double> arrivals;  // here: scans received (steady s)
  wheelchair_hw::FakeRplidar::Options fo;
  fo.samples_per_revolution = 360;
  fo.revolutions_per_s = args.rate_hz;
  fo.typical_mode = args.mode == "standard" ? 0 : args.mode == "express" ? 1 : args.mode == "ultra" ? 2 : 3;
  fo.on_revolution_closed = [&](double t) {
    std::lock_guard<std::mutex> lock(mutex);
    starts.push_back(t);
  };
  wheelchair_hw::FakeRplidar fake(fo);

  const std::string name = ros::this_node::getName() + "_hw";
  ros::NodeHandle params(name);
  params.setParam("lidars", std::vector<std::string>{"laser"});
  params.setParam("laser/device", fake.path());
  params.setParam("laser/model", std::string("A2M8"));
  params.setParam("laser/scan_mode", args.mode);
  params.setParam("laser/beams", 360);
  params.setParam("laser/rate_hz", args.rate_hz);
  params.setParam("base/backend", std::string("none"));
  params.setParam("lcm_url", std::string(""));

  ros::NodeHandle nh;
  const std::string topic = name + "_scan";
  ros::Subscriber sub = nh.subscribe<sensor_msgs::LaserScan>(topic, 100, [&](const sensor_msgs::LaserScan::ConstPtr&) {
    const double t = steadyNow();
    std::lock_guard<std::mutex> lock(mutex);
    arrivals.push_back(t);
  });
  ros::AsyncSpinner spinner(1);
  spinner.start();

  nodelet::Loader loader(false);
  ros::M_string remap{{ros::names::resolve("laser/scan"), ros::names::resolve(topic)}};
  if (!loader.load(name, "wheelchair_hw/Hw", remap, {})) {
    std::fprintf(stderr, "hw_latency_bench: cannot load wheelchair_hw/Hw\n");
    return 1;
  }
  const int warmup = 5;
  const double deadline = steadyNow() + 30.0 + (args.scans + warmup) / args.rate_hz * 2.0;
  while (steadyNow() < deadline) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (static_cast<int>(arrivals.size()) >= args.scans + warmup) break;
    }
    ros::WallDuration(0.05).sleep();
  }
  loader.unload(name);
  spinner.stop();

  std::lock_guard<std::mutex> lock(mutex);
  std::vector<double> latency_ms;
  for (std::size_t i = warmup; i < arrivals.size(); ++i) {
    // The closing bytes written last before the scan arrived are the ones that closed it.
    auto it = std::upper_bound(starts.begin(), starts.end(), arrivals[i]);
    if (it == starts.begin()) continue;
    latency_ms.push_back((arrivals[i] - *(it - 1)) * 1000.0);
  }
  if (latency_ms.size() < 10) {
    std::fprintf(stderr, "hw_latency_bench: only %zu scans arrived\n", latency_ms.size());
    return 1;
  }
  std::printf(
      "{\"bench\": \"hw_scan_latency\", \"mode\": \"%s\", \"rate_hz\": %.1f, \"scans\": %zu, \"median_ms\": %.3f, "
      "\"p90_ms\": %.3f, \"p99_ms\": %.3f, \"max_ms\": %.3f, \"goal_ms\": 2.0}\n",
      args.mode.c_str(), args.rate_hz, latency_ms.size(), percentile(latency_ms, 0.5), percentile(latency_ms, 0.9),
      percentile(latency_ms, 0.99), *std::max_element(latency_ms.begin(), latency_ms.end()));
  return 0;
}
