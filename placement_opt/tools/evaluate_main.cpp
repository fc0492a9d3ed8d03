// evaluate: scores one sensor configuration with the placement objective
// (simulator + SLAM + metric in one process). The last stdout line is
//   {"objective", "ci95", "rpe_trans", "rpe_rot_deg", "ate_rmse", "wall_s", ...}
// Bad input: a message naming the file or option, exit 2.
#include <time.h>

#include <cstdlib>
#include <iostream>
#include <string>

#include "placement_opt/sim_slam_objective.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/config_reader.h"
#include "wheelchair_hw/json_object.h"
#include "wheelchair_hw/usage_error.h"
#include "wheelchair_hw/sensor_config.h"

using wheelchair_hw::UsageError;

namespace {
const char* const kUsage =
    "usage: evaluate --sensors FILE [--world W] [--circuit C] [--plugin P] [--repeats K] [--seed N]\n"
    "                [--metric eq4_11|rpe|ate_rmse|weighted] [--slam-config FILE] [--model FILE]\n"
    "                [--trajectory online|revised]\n"
    "  defaults: small_room, back_and_forth, likelihood_field, 1 repeat, seed 1, eq4_11\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace placement_opt;
  std::string sensors_file, model_file, slam_file, plugin, metric;
  SimSlamObjective::Options o;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw UsageError(a + " needs a value");
        return argv[++i];
      };
      if (a == "--sensors") {
        sensors_file = value();
      } else if (a == "--world") {
        o.worlds = {value()};
      } else if (a == "--circuit") {
        o.circuits = {value()};
      } else if (a == "--plugin") {
        plugin = value();
      } else if (a == "--repeats") {
        o.repeats = static_cast<int>(UsageError::integer(a, value(), 1));
      } else if (a == "--seed") {
        o.seed = static_cast<uint64_t>(UsageError::integer(a, value(), 0));
      } else if (a == "--metric") {
        metric = value();
      } else if (a == "--slam-config") {
        slam_file = value();
      } else if (a == "--model") {
        model_file = value();
      } else if (a == "--trajectory") {
        o.trajectory = value();
      } else if (a == "-h" || a == "--help") {
        std::cout << kUsage;
        return 0;
      } else {
        throw UsageError("unknown argument '" + a + "'");
      }
    }
    if (sensors_file.empty()) throw UsageError("--sensors FILE is required");
  } catch (const UsageError& e) {
    std::cerr << "evaluate: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    if (!model_file.empty()) o.model = wheelchair_hw::WheelchairModel::load(model_file);
    YAML::Node slam = slam_file.empty() ? YAML::Node(YAML::NodeType::Map) : wheelchair_hw::ConfigReader::loadFile(slam_file);
    if (!plugin.empty()) slam["plugin"] = plugin;
    o.slam = slam_plugins::SlamConfig::parse(slam, slam_file.empty() ? std::string("--plugin") : slam_file);
    if (!metric.empty()) o.metric.kind = metric;
    o.metric.global_every_s = 0.1;
    const auto mounts = wheelchair_hw::SensorConfig::load(sensors_file, o.model);
    const SimSlamObjective objective(o);
    timespec cpu0{}, cpu1{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu0);
    const Score s = objective.evaluateMounts(mounts);
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu1);
    const double cpu_s = (cpu1.tv_sec - cpu0.tv_sec) + 1e-9 * (cpu1.tv_nsec - cpu0.tv_nsec);
    std::cout << wheelchair_hw::JsonObject()
                     .add("objective", s.value)
                     .add("ci95", s.ci95)
                     .add("rpe_trans", s.rpe_trans)
                     .add("rpe_rot_deg", s.rpe_rot_deg)
                     .add("ate_rmse", s.ate_rmse)
                     .add("wall_s", s.wall_s, "%.4f")
                     .add("cpu_s", cpu_s, "%.4f")
                     .add("ok", s.ok)
                     .add("reason", s.reason)
                     .add("repeats", s.repeats)
                     .add("per_seed", s.per_seed)
                     .str()
              << std::endl;
    return s.ok ? 0 : 1;
  } catch (const wheelchair_hw::ConfigError& e) {
    std::cerr << "evaluate: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "evaluate: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "evaluate: " << e.what() << "\n";
    return 1;
  }
}
