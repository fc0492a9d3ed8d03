// run_circuit: drives the simulated chair round a circuit in lockstep, as fast
// as the CPU allows, and records the run:
//   DIR/run.bag                 scans, odom, tf, tf_static, ground_truth, cmd_vel, clock
//   DIR/ground_truth.tum        true poses (map frame), 100 Hz
//   DIR/odometry.tum            odometry poses (odom frame), 100 Hz
//   DIR/sensors.yaml            the sensors as driven (x, y, z form)
//   DIR/robot_description.urdf  the chair with those sensors
//   DIR/circuit.png             with --plot: map, paths, chair and sensors at the start
//   DIR/summary.json            what ran and what it cost
// The last stdout line is one JSON object starting with sim_s, wall_s, rtf,
// scans, collisions. Bad input: the error on stderr, exit status 2 and nothing
// written. Other failures: exit status 1. Outputs are written under
// temporary names and renamed at the end.
#include <rosbag/bag.h>
#include <rosgraph_msgs/Clock.h>
#include <sys/stat.h>
#include <unistd.h>

#include <geometry_msgs/Twist.h>
#include <tf2_msgs/TFMessage.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "wheelchair_hw/usage_error.h"
#include "wheelchair_hw/atomic_file.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/json_object.h"
#include "wheelchair_hw/ros_conversions.h"
#include "wheelchair_hw/sensor_config.h"
#include "wheelchair_hw/stamped_pose.h"
#include "wheelchair_hw/urdf_writer.h"
#include "wheelchair_sim/circuit_runner.h"
#include "wheelchair_hw/make_directories.h"
#include "wheelchair_hw/map_picture.h"
#include "wheelchair_sim/simulation_setup.h"
#include "wheelchair_hw/tum_file.h"

namespace {

using wheelchair_hw::ConfigError;
using wheelchair_hw::StampedPose;
using wheelchair_sim::Simulation;

// Simulated time 0 is this ROS time, so that no stamp is ever ros::Time(0)
// ("no time" to tf and rosbag).
constexpr double kEpoch = 1000.0;

volatile std::sig_atomic_t g_interrupted = 0;  // the signal's number
void onSignal(int sig) { g_interrupted = sig; }

struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

// A command-line mistake: exit status 2 with the usage.
using wheelchair_hw::UsageError;

const char* kUsage =
    "usage: run_circuit --out DIR [--world W] [--circuit C] [--sensors FILE] [--seed N]\n"
    "                   [--model FILE] [--noise thesis|probabilistic|none] [--plot]\n"
    "  --world    world name or file (default small_room)\n"
    "  --circuit  back_and_forth or a circuit YAML (default back_and_forth)\n"
    "  --sensors  sensor YAML (default: one 180 deg, 18 m LiDAR at the front)\n"
    "  --seed     random seed, a non-negative integer (default 1)\n"
    "  --model    chair model YAML (default: the Intellwheels chair)\n"
    "  --noise    odometry noise model (default thesis)\n"
    "  --plot     also write DIR/circuit.png\n";

struct Arguments {
  wheelchair_sim::SimulationSetup::Options setup;
  std::string out;
  bool plot = false;
};

uint64_t parseSeed(const std::string& text) {
  if (text.empty() || text[0] == '-' || text[0] == '+') throw UsageError("--seed: '" + text + "' is not a non-negative integer");
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (errno != 0 || end == text.c_str() || *end != '\0') {
    throw UsageError("--seed: '" + text + "' is not a non-negative integer");
  }
  return v;
}

Arguments parseArguments(int argc, char** argv) {
  Arguments a;
  a.setup.world = "small_room";
  a.setup.circuit = "back_and_forth";
  a.setup.noise = "thesis";
  a.setup.seed = 1;
  a.setup.key_prefix = "--";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(arg + ": missing value");
      const std::string v = argv[++i];
      if (v.empty()) throw UsageError(arg + ": empty value");
      return v;
    };
    if (arg == "--world") {
      a.setup.world = value();
    } else if (arg == "--circuit") {
      a.setup.circuit = value();
    } else if (arg == "--sensors") {
      a.setup.sensors = value();
    } else if (arg == "--model") {
      a.setup.model = value();
    } else if (arg == "--noise") {
      a.setup.noise = value();
    } else if (arg == "--seed") {
      a.setup.seed = parseSeed(value());
    } else if (arg == "--out") {
      a.out = value();
    } else if (arg == "--plot") {
      a.plot = true;
    } else if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else {
      throw UsageError("unknown argument '" + arg + "'");
    }
  }
  if (a.out.empty()) throw UsageError("--out DIR is required");
  return a;
}

// Writes the run into a bag as it happens and keeps both trajectories.
class BagRecorder : public wheelchair_sim::CircuitRunner::Listener {
 public:
  BagRecorder(rosbag::Bag& bag, const std::vector<wheelchair_hw::SensorMount>& sensors) : bag_(bag) {
    for (const auto& m : sensors) scan_topics_[m.name] = "/" + m.name + "/scan";
  }

  // The state before the first tick: static frames, and odom / tf / ground
  // truth at time 0 so that the first scan (stamped 0) has a transform.
  void start(const Simulation& sim) {
    const ros::Time t = wheelchair_hw::toRosTime(kEpoch);
    tf2_msgs::TFMessage statics;
    for (const auto& m : sim.sensors()) statics.transforms.push_back(wheelchair_hw::mountTransform(m, t));
    auto header = boost::make_shared<ros::M_string>();
    (*header)["callerid"] = "/run_circuit";
    (*header)["latching"] = "1";
    (*header)["topic"] = "/tf_static";
    (*header)["type"] = ros::message_traits::datatype(statics);
    (*header)["md5sum"] = ros::message_traits::md5sum(statics);
    (*header)["message_definition"] = ros::message_traits::definition(statics);
    write("/tf_static", t, statics, header);
    writeState(sim);
  }

  void onScan(const Simulation&, const wheelchair_hw::Scan& scan) override {
    const ros::Time t = wheelchair_hw::toRosTime(kEpoch + scan.stamp);
    wheelchair_hw::toLaserScan(scan, t, scan_msg_);
    write(scan_topics_.at(scan.mount.name), t, scan_msg_);
  }

  void onTick(const Simulation& sim, const wheelchair_hw::VelocityCommand& command) override {
    if (g_interrupted) throw Interrupted();
    // The command was given at the start of the tick.
    const ros::Time given = wheelchair_hw::toRosTime(kEpoch + sim.time() - sim.options().tick);
    geometry_msgs::Twist twist;
    twist.linear.x = command.linear;
    twist.angular.z = command.angular;
    write("/cmd_vel", given, twist);
    writeState(sim);
  }

  const std::vector<StampedPose>& groundTruth() const { return ground_truth_; }
  const std::vector<StampedPose>& odometry() const { return odometry_; }
  const std::map<std::string, uint64_t>& counts() const { return counts_; }

 private:
  template <class M>
  void write(const std::string& topic, const ros::Time& t, const M& msg,
             const boost::shared_ptr<ros::M_string>& header = boost::shared_ptr<ros::M_string>()) {
    bag_.write(topic, t, msg, header);
    ++counts_[topic];
  }

  void writeState(const Simulation& sim) {
    const double stamp = kEpoch + sim.time();
    const ros::Time t = wheelchair_hw::toRosTime(stamp);
    rosgraph_msgs::Clock clock;
    clock.clock = t;
    write("/clock", t, clock);
    write("/odom", t, wheelchair_hw::toOdometry(sim.odometry(), sim.odometryVelocity(), t, "odom", "base_link"));
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(wheelchair_hw::toTransformStamped(sim.odometry(), t, "odom", "base_link"));
    write("/tf", t, tf);
    write("/ground_truth", t, wheelchair_hw::toOdometry(sim.groundTruth(), sim.velocity(), t, "map", "base_link"));
    ground_truth_.push_back({stamp, sim.groundTruth()});
    odometry_.push_back({stamp, sim.odometry()});
  }

  rosbag::Bag& bag_;
  std::map<std::string, std::string> scan_topics_;
  std::map<std::string, uint64_t> counts_;
  sensor_msgs::LaserScan scan_msg_;
  std::vector<StampedPose> ground_truth_;
  std::vector<StampedPose> odometry_;
};

int run(const Arguments& args) {
  const auto wall_start = std::chrono::steady_clock::now();
  // 1. Everything that can be wrong with the input, before any output.
  std::unique_ptr<wheelchair_sim::SimulationSetup> setup;
  try {
    setup = std::make_unique<wheelchair_sim::SimulationSetup>(args.setup);
  } catch (const ConfigError& e) {
    std::cerr << "run_circuit: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "run_circuit: " << e.what() << "\n";
    return 2;
  }
  Simulation& sim = setup->simulation();
  wheelchair_sim::Circuit& circuit = *setup->circuit();

  // 2. Run, recording into a temporary bag.
  wheelchair_hw::makeDirectories(args.out);
  const std::string dir = args.out + "/";
  const std::string suffix = ".tmp." + std::to_string(::getpid());
  const std::string bag_tmp = dir + "run.bag" + suffix;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  wheelchair_sim::CircuitRunner::Result result;
  rosbag::Bag bag;
  std::unique_ptr<BagRecorder> rec;
  try {
    bag.open(bag_tmp, rosbag::bagmode::Write);
    rec = std::make_unique<BagRecorder>(bag, setup->sensors());
    rec->start(sim);
    result = wheelchair_sim::CircuitRunner::run(sim, circuit, rec.get());
    bag.close();
  } catch (...) {
    bag.close();
    ::unlink(bag_tmp.c_str());
    throw;
  }

  // 3. The other files, each atomically, then the bag under its final name,
  // then the summary last.
  try {
    wheelchair_hw::TumFile::write(dir + "ground_truth.tum", rec->groundTruth());
    wheelchair_hw::TumFile::write(dir + "odometry.tum", rec->odometry());
    wheelchair_hw::AtomicFile::write(dir + "sensors.yaml", wheelchair_hw::SensorConfig::toYaml(setup->sensors()));
    wheelchair_hw::AtomicFile::write(dir + "robot_description.urdf",
                                     wheelchair_hw::UrdfWriter::write(setup->model(), setup->sensors()));
    if (args.plot) {
      wheelchair_hw::MapPicture picture(setup->world()->referenceMap());
      // Odometry drawn in the map frame: the odom frame starts at the start pose.
      std::vector<wheelchair_hw::Pose2D> odom_in_map;
      odom_in_map.reserve(rec->odometry().size());
      for (const StampedPose& p : rec->odometry()) odom_in_map.push_back(setup->start() * p.pose);
      picture.drawPath(odom_in_map, wheelchair_hw::MapPicture::kOdometry);
      picture.drawPath(rec->groundTruth(), wheelchair_hw::MapPicture::kGroundTruth);
      picture.drawSensors(setup->start(), setup->sensors(), wheelchair_hw::MapPicture::kFieldOfView);
      picture.drawChair(setup->start(), setup->model().footprint, wheelchair_hw::MapPicture::kChair);
      picture.write(dir + "circuit.png");
    }
    if (std::rename(bag_tmp.c_str(), (dir + "run.bag").c_str()) != 0) {
      throw std::runtime_error(dir + "run.bag: rename failed: " + std::strerror(errno));
    }
  } catch (...) {
    ::unlink(bag_tmp.c_str());
    throw;
  }

  const double rtf = result.wall_s > 0.0 ? result.sim_s / result.wall_s : 0.0;
  const wheelchair_hw::Pose2D& gt = sim.groundTruth();
  const wheelchair_hw::Pose2D odom_in_map = setup->start() * sim.odometry();
  wheelchair_hw::JsonObject topics;
  for (const auto& kv : rec->counts()) topics.add(kv.first, static_cast<uint64_t>(kv.second));
  const double total_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  wheelchair_hw::JsonObject line;
  line.add("sim_s", result.sim_s, "%.2f")
      .add("wall_s", result.wall_s, "%.4f")
      .add("rtf", rtf, "%.1f")
      .add("scans", result.scans)
      .add("collisions", result.collisions)
      .add("ticks", result.ticks)
      .add("finished", result.finished)
      .add("world", setup->worldFile())
      .add("circuit", circuit.name())
      .add("sensors", static_cast<uint64_t>(setup->sensors().size()))
      .add("seed", static_cast<uint64_t>(args.setup.seed))
      .add("noise", args.setup.noise)
      .add("start", std::vector<double>{setup->start().x, setup->start().y, setup->start().theta})
      .add("start_from", setup->startSource())
      .add("final_ground_truth", std::vector<double>{gt.x, gt.y, gt.theta})
      .add("final_odometry_error_m", std::hypot(odom_in_map.x - gt.x, odom_in_map.y - gt.y))
      .add("total_wall_s", total_wall, "%.4f")
      .add("out", args.out)
      .addRaw("topics", topics.str());
  wheelchair_hw::AtomicFile::write(dir + "summary.json", line.str() + "\n");
  std::cout << line.str() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  try {
    args = parseArguments(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "run_circuit: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    return run(args);
  } catch (const Interrupted&) {
    std::cerr << "run_circuit: interrupted; nothing written under the final names\n";
    return 128 + static_cast<int>(g_interrupted);
  } catch (const std::exception& e) {
    std::cerr << "run_circuit: " << e.what() << "\n";
    return 1;
  }
}
