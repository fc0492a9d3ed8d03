// sim_rtf: runs a circuit in lockstep as fast as possible, several times, and
// prints one JSON line with the median real-time factor and this process's
// peak RSS. sim_bench runs it as a child so that its RSS excludes MRPT.
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/json_object.h"
#include "wheelchair_hw/sensor_config.h"
#include "wheelchair_sim/circuit.h"
#include "wheelchair_sim/circuit_runner.h"
#include "wheelchair_sim/simulation.h"
#include "wheelchair_sim/world_loader.h"

using namespace wheelchair_sim;

namespace {
// Reads every range so that nothing the benchmark times can be skipped.
struct Checksum : CircuitRunner::Listener {
  double sum = 0.0;
  void onScan(const Simulation&, const wheelchair_hw::Scan& s) override {
    for (float r : s.ranges) {
      if (r < 1e30f && r > -1e30f) sum += r;
    }
  }
};

int usage() {
  std::cerr << "usage: sim_rtf [--world W] [--circuit C] [--sensors FILE] [--repeats N] [--seed N]\n"
               "  default sensor: one 360-beam, 360 deg, 20 m LiDAR at 10 Hz\n";
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  std::string world_name = "small_room", circuit_name = "back_and_forth", sensors_file;
  int repeats = 5;
  uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--world" && has_value) {
      world_name = argv[++i];
    } else if (a == "--circuit" && has_value) {
      circuit_name = argv[++i];
    } else if (a == "--sensors" && has_value) {
      sensors_file = argv[++i];
    } else if (a == "--repeats" && has_value) {
      repeats = std::atoi(argv[++i]);
      if (repeats < 1) return usage();
    } else if (a == "--seed" && has_value) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else {
      std::cerr << "sim_rtf: bad argument '" << a << "'\n";
      return usage();
    }
  }
  try {
    const wheelchair_hw::WheelchairModel model;
    std::vector<wheelchair_hw::SensorMount> sensors;
    if (sensors_file.empty()) {
      wheelchair_hw::SensorMount m = wheelchair_hw::SensorConfig::defaultSensor(model);
      m.fov = 2.0 * M_PI;
      m.beams = 360;
      m.max_range = 20.0;
      m.rate_hz = 10.0;
      sensors.push_back(m);
    } else {
      sensors = wheelchair_hw::SensorConfig::load(sensors_file, model);
    }
    const std::shared_ptr<World> world = WorldLoader::load(world_name);
    std::vector<double> rtfs;
    CircuitRunner::Result last;
    double checksum = 0.0;
    for (int r = 0; r < repeats; ++r) {
      auto circuit = Circuit::load(circuit_name, model);
      Simulation::Options o;
      o.seed = seed + r;
      if (!circuit->start(o.start) && !world->defaultStart(o.start)) {
        throw wheelchair_hw::ConfigError(world_name, "start", "neither the circuit nor the world gives a start pose");
      }
      Simulation sim(world, model, sensors, OdometryNoise::create("thesis"), o);
      Checksum sum;
      last = CircuitRunner::run(sim, *circuit, &sum);
      checksum += sum.sum;
      rtfs.push_back(last.sim_s / last.wall_s);
    }
    std::sort(rtfs.begin(), rtfs.end());
    struct rusage usage;
    getrusage(RUSAGE_SELF, &usage);
    std::cout << wheelchair_hw::JsonObject()
                     .add("rtf", rtfs[rtfs.size() / 2], "%.1f")
                     .add("rtf_min", rtfs.front(), "%.1f")
                     .add("rtf_max", rtfs.back(), "%.1f")
                     .add("runs", repeats)
                     .add("sim_s", last.sim_s, "%.2f")
                     .add("wall_s", last.wall_s, "%.4f")
                     .add("scans", last.scans)
                     .add("collisions", last.collisions)
                     .add("peak_rss_mb", usage.ru_maxrss / 1024.0, "%.1f")
                     .add("checksum", checksum, "%.3f")
                     .str()
              << std::endl;
  } catch (const wheelchair_hw::ConfigError& e) {
    std::cerr << "sim_rtf: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sim_rtf: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
