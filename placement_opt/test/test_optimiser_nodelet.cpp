// The gtest node of optimiser_nodelet.test: checks the Optimiser nodelet from
// outside (its topics, its output folder, the manager's services, unloading it
// while it runs), and reads parameters with OptimiserParameters against the
// real parameter server.
//
// Parameters (private): ~optimiser (the nodelet's name, /optimiser), ~manager
// (/manager), ~config (the tiny optimisation it runs), ~out_dir (its output
// folder), ~budget (what the config gives: 6), ~timeout (s to wait for ~done).
#include <gtest/gtest.h>
#include <nodelet/NodeletList.h>
#include <nodelet/NodeletLoad.h>
#include <nodelet/NodeletUnload.h>
#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcValue.h>
#include <rosgraph_msgs/Log.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "optimiser_parameters.h"
#include "placement_opt/evaluation_store.h"
#include "placement_opt/optimise_config.h"
#include "placement_opt/sim_slam_objective.h"
#include "placement_opt/state_space.h"
#include "wheelchair_hw/config_error.h"

namespace placement_opt {
namespace {

using visualization_msgs::Marker;

std::string param(const std::string& key, const std::string& fallback) {
  std::string v;
  return ros::param::get("~" + key, v) ? v : fallback;
}

// Every message received on a topic, in order.
template <class M>
class Recorder {
 public:
  Recorder(const std::string& topic, uint32_t queue = 100) {
    ros::NodeHandle nh;
    sub_ = nh.subscribe<M>(topic, queue, [this](const typename M::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      messages_.push_back(m);
    });
  }
  std::vector<typename M::ConstPtr> all() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }
  uint32_t publishers() const { return sub_.getNumPublishers(); }

 private:
  ros::Subscriber sub_;
  mutable std::mutex mutex_;
  std::vector<typename M::ConstPtr> messages_;
};

// Polls `done` (wall time) until it holds or timeout_s passes; returns its last value.
bool waitFor(const std::function<bool()>& done, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (ros::ok() && std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return done();
}

std::vector<std::string> readLines(const std::string& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

bool advertised(const std::string& topic) {
  ros::master::V_TopicInfo topics;
  if (!ros::master::getTopics(topics)) return false;
  return std::any_of(topics.begin(), topics.end(), [&](const ros::master::TopicInfo& t) { return t.name == topic; });
}

// How many nodes publish `topic`, from the master (0 when it does not answer).
int publishersOf(const std::string& topic) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", args, result, payload, false)) return 0;
  XmlRpc::XmlRpcValue& publishers = payload[0];
  for (int i = 0; i < publishers.size(); ++i) {
    if (static_cast<std::string>(publishers[i][0]) == topic) return publishers[i][1].size();
  }
  return 0;
}

std::vector<std::string> loadedNodelets() {
  nodelet::NodeletList list;
  if (!ros::service::call(param("manager", "/manager") + "/list", list)) return {"<the manager does not answer>"};
  return list.response.nodelets;
}

bool listed(const std::string& name) {
  const std::vector<std::string> names = loadedNodelets();
  return std::find(names.begin(), names.end(), name) != names.end();
}

PlacementState stateFromJson(const YAML::Node& sensors) {
  PlacementState state;
  for (const YAML::Node& s : sensors) {
    SensorGene g;
    g.s = s["s"].as<double>();
    g.yaw_deg = s["yaw_deg"].as<double>();
    g.fov_deg = s["fov_deg"].as<double>();
    g.range_m = s["range_m"].as<double>();
    g.z_m = s["z_m"].as<double>();
    g.beams_per_deg = s["beams_per_deg"].as<double>();
    state.sensors.push_back(g);
  }
  return state;
}

TEST(OptimiserNodelet, RunsTheConfigToTheEndAndWritesTheReport) {
  const std::string node = param("optimiser", "/optimiser");
  const std::string out_dir = param("out_dir", "");
  const OptimiseConfig config = OptimiseConfig::load(param("config", ""));
  int budget = 0;
  ros::param::get("~budget", budget);
  double timeout = 120.0;
  ros::param::get("~timeout", timeout);
  ASSERT_FALSE(out_dir.empty());
  ASSERT_GT(budget, 0);

  Recorder<std_msgs::String> progress(node + "/progress");
  Recorder<visualization_msgs::MarkerArray> markers(node + "/best_markers");
  Recorder<std_msgs::Bool> done(node + "/done");
  auto finished = [&] {
    for (const auto& m : done.all()) {
      if (m->data) return true;
    }
    return false;
  };
  ASSERT_TRUE(waitFor(finished, timeout)) << "no true on " << node << "/done within " << timeout << " s";
  // Latched, published before done: they come on connections of their own.
  auto best_markers = [&] {
    const auto all = markers.all();
    return !all.empty() && all.back()->markers.size() > 2;
  };
  ASSERT_TRUE(waitFor([&] { return !progress.all().empty() && best_markers(); }, 5.0));

  // Progress: JSON lines within the budget; the last one has the best.
  YAML::Node last;
  for (const auto& m : progress.all()) {
    SCOPED_TRACE(m->data);
    ASSERT_EQ(m->data.find('\n'), std::string::npos);
    const YAML::Node j = YAML::Load(m->data);
    EXPECT_EQ(j["optimiser"].as<std::string>(), "hill_climber");
    EXPECT_EQ(j["budget"].as<int>(), budget);
    EXPECT_GE(j["used"].as<int>(), 1);
    EXPECT_LE(j["used"].as<int>(), budget);
    last = j;
  }
  ASSERT_TRUE(last["best"].IsSequence()) << "no best in the last progress";
  EXPECT_EQ(last["used"].as<int>(), budget);
  EXPECT_TRUE(std::isfinite(last["best_value"].as<double>()));
  EXPECT_TRUE(last["eta_s"].IsDefined());

  // Markers: the footprint, and an arrow and a wedge per sensor at the best's mounts.
  const visualization_msgs::MarkerArray& array = *markers.all().back();
  const StateSpace space(config.space, config.objective.model);
  const std::vector<wheelchair_hw::SensorMount> mounts =
      space.mounts(stateFromJson(last["best"]), config.objective.sensor);
  ASSERT_EQ(mounts.size(), static_cast<std::size_t>(config.space.sensors));
  std::vector<const Marker*> strips, arrows, fans;
  for (const Marker& m : array.markers) {
    EXPECT_EQ(m.header.frame_id, "base_link") << m.ns;
    if (m.type == Marker::LINE_STRIP && m.ns == "footprint") strips.push_back(&m);
    if (m.type == Marker::ARROW) arrows.push_back(&m);
    if (m.type == Marker::TRIANGLE_LIST) fans.push_back(&m);
  }
  ASSERT_EQ(strips.size(), 1u);
  EXPECT_EQ(strips[0]->points.size(), config.objective.model.footprint.vertices().size() + 1);
  ASSERT_EQ(arrows.size(), mounts.size());
  EXPECT_EQ(fans.size(), mounts.size());
  for (std::size_t i = 0; i < mounts.size(); ++i) {
    EXPECT_NEAR(arrows[i]->pose.position.x, mounts[i].x, 1e-6);
    EXPECT_NEAR(arrows[i]->pose.position.y, mounts[i].y, 1e-6);
    EXPECT_NEAR(2.0 * std::atan2(arrows[i]->pose.orientation.z, arrows[i]->pose.orientation.w), mounts[i].yaw, 1e-6);
  }

  // The report: summary.json and one row per evaluation.
  EXPECT_TRUE(std::filesystem::is_regular_file(out_dir + "/summary.json"));
  EXPECT_NO_THROW(YAML::LoadFile(out_dir + "/summary.json"));
  const std::vector<std::string> rows = readLines(out_dir + "/evaluations.csv");
  EXPECT_EQ(rows.size(), 1u + static_cast<std::size_t>(budget)) << "header + one row per evaluation";

  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(out_dir);
}

// Loads an Optimiser with these parameters into the manager: it must log an
// ERROR containing `expected`, advertise and publish nothing, and leave the
// manager (and the good optimiser) running; then unloads it.
void expectRejected(const std::string& name, const std::map<std::string, std::string>& params,
                    const std::string& expected) {
  const std::string manager = param("manager", "/manager");
  // /rosout itself (rostest starts no rosout node): connected to every node that logs.
  Recorder<rosgraph_msgs::Log> log("/rosout", 1000);
  auto connected = [&] {
    const int n = static_cast<int>(log.publishers());
    return n > 0 && n >= publishersOf("/rosout");
  };
  ASSERT_TRUE(waitFor(connected, 10.0)) << "not connected to every publisher of /rosout";
  Recorder<std_msgs::Bool> done(name + "/done");
  Recorder<std_msgs::String> progress(name + "/progress");
  for (const auto& kv : params) ros::param::set(name + "/" + kv.first, kv.second);

  nodelet::NodeletLoad load;
  load.request.name = name;
  load.request.type = "placement_opt/Optimiser";
  ASSERT_TRUE(ros::service::call(manager + "/load_nodelet", load)) << manager << "/load_nodelet";
  EXPECT_TRUE(load.response.success) << "onInit must not throw";

  auto reported = [&] {
    for (const auto& m : log.all()) {
      if (m->level == rosgraph_msgs::Log::ERROR && m->msg.find(expected) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(waitFor(reported, 10.0)) << "no ERROR naming '" << expected << "' on /rosout";
  std::this_thread::sleep_for(std::chrono::seconds(3));
  EXPECT_TRUE(done.all().empty());
  EXPECT_TRUE(progress.all().empty());
  EXPECT_FALSE(advertised(name + "/done"));
  EXPECT_TRUE(listed(name)) << "the manager is not running it (or not answering)";
  EXPECT_TRUE(listed(param("optimiser", "/optimiser"))) << "the good optimiser went away";

  nodelet::NodeletUnload unload;
  unload.request.name = name;
  EXPECT_TRUE(ros::service::call(manager + "/unload_nodelet", unload) && unload.response.success);
  EXPECT_FALSE(listed(name));
  for (const auto& kv : params) ros::param::del(name + "/" + kv.first);
}

TEST(OptimiserNodelet, MissingConfigFileIsReported) {
  const std::string missing = "/nonexistent/placement_opt_test/no_such_config.yaml";
  const std::string out_dir = "/tmp/placement_opt_test_never_made_" + std::to_string(::getpid());
  expectRejected("/optimiser_missing_config", {{"config", missing}, {"out_dir", out_dir}}, missing);
  EXPECT_FALSE(std::filesystem::exists(out_dir));
}

TEST(OptimiserNodelet, MissingOutDirIsReported) {
  expectRejected("/optimiser_no_out_dir", {{"config", param("config", "")}}, "~out_dir");
}

// Loads an Optimiser named `name` on `config` into `out_dir`, `budget` evaluations.
bool loadOptimiser(const std::string& name, const std::string& config, const std::string& out_dir, int budget) {
  ros::param::set(name + "/config", config);
  ros::param::set(name + "/out_dir", out_dir);
  ros::param::set(name + "/budget", budget);
  nodelet::NodeletLoad load;
  load.request.name = name;
  load.request.type = "placement_opt/Optimiser";
  return ros::service::call(param("manager", "/manager") + "/load_nodelet", load) && load.response.success;
}

// Unloads `name`; returns the seconds the manager took (< 0: it failed).
double unloadOptimiser(const std::string& name) {
  const auto t0 = std::chrono::steady_clock::now();
  nodelet::NodeletUnload unload;
  unload.request.name = name;
  const bool ok =
      ros::service::call(param("manager", "/manager") + "/unload_nodelet", unload) && unload.response.success;
  ros::param::del(name);
  return ok ? std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() : -1.0;
}

// A genetic algorithm of population 20 on the tiny config's room: each batch
// (a generation) takes some twenty evaluations' time.
const int kPopulation = 20;
std::string geneticConfig(const std::string& file) {
  std::ofstream(file) << "description: \"rostest: unloaded mid-run\"\n"
                         "space: {sensors: 1, perimeter: true, orientation: true, fov: {fixed: 180},\n"
                         "        range: {fixed: 20}}\n"
                         "objective: {worlds: [small_room], circuits: [back_and_forth], metric: eq4_11,\n"
                         "            repeats: 1, seed: 1}\n"
                         "slam: {plugin: likelihood_field}\n"
                         "optimiser: {name: genetic, population: "
                      << kPopulation << ", seed: 1}\nbudget: 300\nthreshold: 13\n";
  return file;
}

std::size_t storedEvaluations(const std::string& config, const std::string& out_dir) {
  const SimSlamObjective objective(OptimiseConfig::load(config).objective);
  return EvaluationStore(out_dir + "/evaluations.sqlite", objective.configJson()).size();
}

// Unloaded during its second generation, an Optimiser stops within about an
// evaluation (not at the end of the batch, nor after writing the report),
// leaves the manager answering and a store that another Optimiser on the same
// folder resumes from.
TEST(OptimiserNodelet, UnloadedMidRunItStopsWithinAnEvaluationAndResumes) {
  const std::string out_dir = param("out_dir", "") + "_unloaded";
  const std::string config = geneticConfig(out_dir + ".yaml");
  const std::string name = "/optimiser_unloaded";
  Recorder<std_msgs::String> progress(name + "/progress");
  ASSERT_TRUE(loadOptimiser(name, config, out_dir, 0));
  // The first generation's scores come together, once it is all computed.
  ASSERT_TRUE(waitFor([&] { return !progress.all().empty(); }, 60.0)) << "no progress from " << name;
  const double unload_s = unloadOptimiser(name);
  ASSERT_GE(unload_s, 0.0) << "the manager did not unload " << name;
  const YAML::Node first = YAML::Load(progress.all().front()->data);
  const double evaluation_s = first["elapsed_s"].as<double>() / first["computed"].as<double>();
  EXPECT_LT(unload_s, 0.5 + 8.0 * evaluation_s) << "one evaluation takes " << evaluation_s << " s";

  EXPECT_FALSE(listed(name));
  EXPECT_TRUE(listed(param("optimiser", "/optimiser"))) << "the manager does not answer";
  const std::size_t kept = storedEvaluations(config, out_dir);
  EXPECT_GE(kept, static_cast<std::size_t>(kPopulation));
  EXPECT_LT(kept, 300u);

  // Again on the same folder, as far as the first generation: all from the store.
  const std::string again = "/optimiser_resumed";
  Recorder<std_msgs::String> resumed(again + "/progress");
  Recorder<std_msgs::Bool> done(again + "/done");
  ASSERT_TRUE(loadOptimiser(again, config, out_dir, kPopulation));
  auto finished = [&] {
    for (const auto& m : done.all()) {
      if (m->data) return true;
    }
    return false;
  };
  EXPECT_TRUE(waitFor(finished, 60.0)) << "no true on " << again << "/done";
  ASSERT_FALSE(resumed.all().empty());
  const YAML::Node last = YAML::Load(resumed.all().back()->data);
  EXPECT_EQ(last["used"].as<int>(), kPopulation);
  EXPECT_EQ(last["computed"].as<int>(), 0);
  EXPECT_EQ(last["from_store"].as<int>(), kPopulation);
  EXPECT_GE(unloadOptimiser(again), 0.0);
  EXPECT_EQ(storedEvaluations(config, out_dir), kept);
  if (!::testing::Test::HasFailure()) {
    std::filesystem::remove_all(out_dir);
    std::filesystem::remove(config);
  }
}

// Unloaded as soon as it is loaded (its thread may not have started the
// optimisation yet), it stops at once instead of running to the end.
TEST(OptimiserNodelet, UnloadedRightAfterLoadingItStopsAtOnce) {
  const std::string out_dir = param("out_dir", "") + "_at_once";
  const std::string config = geneticConfig(out_dir + ".yaml");
  for (int i = 0; i < 3; ++i) {
    const std::string name = "/optimiser_at_once";
    ASSERT_TRUE(loadOptimiser(name, config, out_dir, 0));
    const double unload_s = unloadOptimiser(name);
    ASSERT_GE(unload_s, 0.0) << "the manager did not unload " << name;
    EXPECT_LT(unload_s, 2.0);
    EXPECT_FALSE(listed(name));
  }
  EXPECT_TRUE(listed(param("optimiser", "/optimiser"))) << "the manager does not answer";
  EXPECT_LT(storedEvaluations(config, out_dir), static_cast<std::size_t>(kPopulation));
  if (!::testing::Test::HasFailure()) {
    std::filesystem::remove_all(out_dir);
    std::filesystem::remove(config);
  }
}

// OptimiserParameters::read against the parameter server.
class ReadParameters : public ::testing::Test {
 protected:
  ros::NodeHandle nh{"~read"};
  void SetUp() override {
    nh.deleteParam("");
    nh.setParam("config", "/some/config.yaml");
    nh.setParam("out_dir", "/tmp/out");
  }
  void TearDown() override { nh.deleteParam(""); }
  // The message of the ConfigError read() throws, or "" when it does not.
  std::string error() {
    try {
      OptimiserParameters::read(nh);
    } catch (const wheelchair_hw::ConfigError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(ReadParameters, Defaults) {
  const OptimiserParameters p = OptimiserParameters::read(nh);
  EXPECT_EQ(p.config, "/some/config.yaml");
  EXPECT_EQ(p.out_dir, "/tmp/out");
  EXPECT_EQ(p.budget, 0);
  EXPECT_EQ(p.workers, 1);
  EXPECT_EQ(p.frame_id, "base_link");
}

TEST_F(ReadParameters, Given) {
  nh.setParam("budget", 12);
  nh.setParam("workers", 2);
  nh.setParam("frame_id", "chair");
  const OptimiserParameters p = OptimiserParameters::read(nh);
  EXPECT_EQ(p.budget, 12);
  EXPECT_EQ(p.workers, 2);
  EXPECT_EQ(p.frame_id, "chair");
}

TEST_F(ReadParameters, BadOnesAreNamed) {
  const std::string ns = nh.getNamespace();
  nh.deleteParam("config");
  EXPECT_NE(error().find(ns + ": ~config: required"), std::string::npos) << error();
  nh.setParam("config", "");
  EXPECT_NE(error().find("~config: required"), std::string::npos) << error();
  nh.setParam("config", 3);
  EXPECT_NE(error().find("~config: expected a string"), std::string::npos) << error();
  nh.setParam("config", "/some/config.yaml");
  nh.deleteParam("out_dir");
  EXPECT_NE(error().find("~out_dir: required"), std::string::npos) << error();
  nh.setParam("out_dir", "/tmp/out");
  nh.setParam("budget", "many");
  EXPECT_NE(error().find("~budget: expected an integer"), std::string::npos) << error();
  nh.setParam("budget", -1);
  EXPECT_NE(error().find("~budget: must be >= 0"), std::string::npos) << error();
  nh.setParam("budget", 6);
  nh.setParam("workers", 0);
  EXPECT_NE(error().find("~workers: must be >= 1"), std::string::npos) << error();
  nh.setParam("workers", 1.5);
  EXPECT_NE(error().find("~workers: expected an integer"), std::string::npos) << error();
  nh.setParam("workers", 1);
  nh.setParam("frame_id", "");
  EXPECT_NE(error().find("~frame_id: must not be empty"), std::string::npos) << error();
  nh.setParam("frame_id", "base_link");
  EXPECT_EQ(error(), "");
}

}  // namespace
}  // namespace placement_opt

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_optimiser_nodelet");
  ros::NodeHandle nh;  // starts the node before the spinner
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
