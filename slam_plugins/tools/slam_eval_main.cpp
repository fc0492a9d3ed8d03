// slam_eval: runs one SLAM backend on a recorded drive (a rosbag: the real
// Freiburg datasets or a simulated run) as fast as possible, scores it, and
// writes its trajectory, map and path plot. The last stdout line is one JSON
// object. Exit 2 on bad input (nothing written), 1 on other failures.
#include <pluginlib/class_loader.hpp>
#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "slam_plugins/bag_dataset.h"
#include "slam_plugins/slam_backend.h"
#include "slam_plugins/slam_config.h"
#include "slam_plugins/slam_evaluation.h"
#include "wheelchair_hw/usage_error.h"
#include "wheelchair_hw/config_error.h"

namespace {

const char* const kUsage =
    "usage: slam_eval --plugin P --bag B --out DIR [--relations R] [--config FILE] [--max-range M]\n"
    "                 [--scan-topic T ...] [--threads N] [--seed N]\n"
    "       slam_eval --list-plugins\n"
    "  --plugin     backend name (see --list-plugins); overrides the config file's plugin\n"
    "  --bag        rosbag with sensor_msgs/LaserScan and odometry (tf odom->base_link or /odom)\n"
    "  --relations  Kümmerle relations file to score against\n"
    "  --config     SLAM configuration YAML (shared options and per-backend sections)\n"
    "  --max-range  overrides the configuration's max_range (m)\n"
    "  --out        output folder: trajectory.tum, trajectory_online.tum, map.yaml/.pgm, map.png,\n"
    "               path.png, metrics.json\n";

using wheelchair_hw::UsageError;

struct Arguments {
  std::string plugin, bag, relations, config, out;
  std::vector<std::string> scan_topics;
  double max_range = 0.0;
  int threads = 0;
  long long seed = -1;
  bool list = false;
};

Arguments parse(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--plugin") {
      a.plugin = value();
    } else if (arg == "--bag") {
      a.bag = value();
    } else if (arg == "--relations") {
      a.relations = value();
    } else if (arg == "--config") {
      a.config = value();
    } else if (arg == "--out") {
      a.out = value();
    } else if (arg == "--scan-topic") {
      a.scan_topics.push_back(value());
    } else if (arg == "--max-range") {
      a.max_range = UsageError::positiveNumber(arg, value());
    } else if (arg == "--threads") {
      a.threads = static_cast<int>(UsageError::positiveNumber(arg, value()));
    } else if (arg == "--seed") {
      a.seed = UsageError::integer(arg, value(), 0);
    } else if (arg == "--list-plugins") {
      a.list = true;
    } else if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else {
      throw UsageError("unknown argument '" + arg + "'");
    }
  }
  if (a.list) return a;
  if (a.bag.empty()) throw UsageError("--bag is required");
  if (a.out.empty()) throw UsageError("--out is required");
  return a;
}

const std::string kPluginPrefix = "slam_plugins/";

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  try {
    args = parse(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "slam_eval: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    pluginlib::ClassLoader<slam_plugins::SlamBackend> loader("slam_plugins", "slam_plugins::SlamBackend");
    if (args.list) {
      for (const std::string& lookup : loader.getDeclaredClasses()) {
        std::cout << (lookup.rfind(kPluginPrefix, 0) == 0 ? lookup.substr(kPluginPrefix.size()) : lookup) << "\n";
      }
      return 0;
    }
    // The configuration file (or none), with --plugin taking precedence.
    YAML::Node root = args.config.empty() ? YAML::Node(YAML::NodeType::Map)
                                          : wheelchair_hw::ConfigReader::loadFile(args.config);
    if (!args.plugin.empty()) root["plugin"] = args.plugin;
    slam_plugins::SlamConfig config =
        slam_plugins::SlamConfig::parse(root, args.config.empty() ? std::string("--plugin") : args.config);
    if (!loader.isClassAvailable(kPluginPrefix + config.plugin)) {
      throw wheelchair_hw::ConfigError(config.plugin, "--plugin", "backend is not exported as a pluginlib plugin");
    }
    if (args.max_range > 0.0) config.options.max_range = args.max_range;
    if (args.threads > 0) config.options.threads = args.threads;
    if (args.seed >= 0) config.options.seed = static_cast<uint64_t>(args.seed);

    slam_plugins::BagDataset::Options bag_options;
    bag_options.scan_topics = args.scan_topics;
    const slam_plugins::Dataset data = slam_plugins::BagDataset::load(args.bag, bag_options);

    boost::shared_ptr<slam_plugins::SlamBackend> backend = loader.createInstance(kPluginPrefix + config.plugin);
    backend->configure(config);

    slam_plugins::SlamEvaluation::Options eval_options;
    eval_options.relations_file = args.relations;
    eval_options.out_dir = args.out;
    const slam_plugins::SlamEvaluation::Result result =
        slam_plugins::SlamEvaluation::run(*backend, config.plugin, data, eval_options);
    std::cout << result.json << std::endl;
  } catch (const wheelchair_hw::ConfigError& e) {
    std::cerr << "slam_eval: " << e.what() << "\n";
    return 2;
  } catch (const pluginlib::PluginlibException& e) {
    std::cerr << "slam_eval: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "slam_eval: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
