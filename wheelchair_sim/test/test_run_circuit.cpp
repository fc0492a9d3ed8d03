// run_circuit as a process: its JSON line, its files, its bag, determinism
// and its refusal of bad input. No ROS master needed.
#include <dirent.h>
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <nav_msgs/Odometry.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "wheelchair_hw/test_scratch_dir.h"

namespace {

struct ProcessResult {
  int status = -1;
  std::string out;  // stdout
  std::string err;  // stderr
  std::string last_line;
};

std::string tempDir() { return wheelchair_hw::testing::scratchDir(); }

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::vector<std::string> listDir(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n != "." && n != "..") out.push_back(n);
    }
    ::closedir(d);
  }
  return out;
}

ProcessResult runCircuit(const std::string& args) {
  static const std::string scratch = tempDir();
  const std::string err_file = scratch + "/stderr.txt";
  const std::string cmd = std::string(RUN_CIRCUIT) + " " + args + " 2>" + err_file;
  ProcessResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0) r.out.append(buf, n);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = readFile(err_file);
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) {
    if (!line.empty()) r.last_line = line;
  }
  return r;
}

// The number after "key": in a flat JSON line (NaN when absent).
double jsonNumber(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const std::size_t at = json.find(k);
  if (at == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + at + k.size(), nullptr);
}

std::size_t lineCount(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

class RunCircuit : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = tempDir();
    first_ = runCircuit("--world small_room --circuit back_and_forth --seed 7 --plot --out " + dir_ + "/a");
  }
  static std::string dir_;
  static ProcessResult first_;
};
std::string RunCircuit::dir_;
ProcessResult RunCircuit::first_;

TEST_F(RunCircuit, PrintsTheJsonLineLast) {
  ASSERT_EQ(first_.status, 0) << first_.err;
  const std::string& j = first_.last_line;
  ASSERT_EQ(j.rfind("{\"sim_s\":", 0), 0u) << j;
  EXPECT_EQ(j.back(), '}');
  // The five keys first, in order.
  std::size_t prev = 0;
  for (const char* key : {"\"sim_s\"", "\"wall_s\"", "\"rtf\"", "\"scans\"", "\"collisions\""}) {
    const std::size_t at = j.find(key);
    ASSERT_NE(at, std::string::npos) << key;
    EXPECT_GE(at, prev) << key;
    prev = at;
  }
  const double sim_s = jsonNumber(j, "sim_s");
  EXPECT_GT(sim_s, 40.0);   // 2 x 12 m at 0.4 m/s plus two half turns
  EXPECT_LT(sim_s, 200.0);
  EXPECT_GT(jsonNumber(j, "wall_s"), 0.0);
  EXPECT_GT(jsonNumber(j, "rtf"), 1.0);
  EXPECT_NEAR(jsonNumber(j, "scans"), sim_s * 10.0, 2.0);
  EXPECT_EQ(jsonNumber(j, "collisions"), 0.0);
  EXPECT_NE(j.find("\"finished\": true"), std::string::npos) << j;
  EXPECT_EQ(readFile(dir_ + "/a/summary.json"), j + "\n");
}

TEST_F(RunCircuit, WritesEveryFileAndNoTemporaries) {
  ASSERT_EQ(first_.status, 0) << first_.err;
  const std::string a = dir_ + "/a/";
  const double ticks = jsonNumber(first_.last_line, "ticks");
  for (const char* tum : {"ground_truth.tum", "odometry.tum"}) {
    const std::string text = readFile(a + tum);
    EXPECT_EQ(static_cast<double>(lineCount(text)), ticks + 1) << tum;  // one pose per tick, plus t = 0
    EXPECT_GT(text.size(), 100u * 1000u) << tum;
    EXPECT_EQ(text.rfind("1000.000000 ", 0), 0u) << tum;  // the epoch
  }
  const std::string gt = readFile(a + "ground_truth.tum");
  EXPECT_EQ(gt.rfind("1000.000000 -6 0 0 0 0 0 1\n", 0), 0u) << gt.substr(0, 80);
  EXPECT_NE(readFile(a + "sensors.yaml").find("name: laser"), std::string::npos);
  EXPECT_NE(readFile(a + "robot_description.urdf").find("laser_link"), std::string::npos);
  const std::string png = readFile(a + "circuit.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  std::set<std::string> files;
  for (const std::string& f : listDir(a)) files.insert(f);
  const std::set<std::string> expected = {"run.bag", "ground_truth.tum", "odometry.tum", "sensors.yaml",
                                          "robot_description.urdf", "circuit.png", "summary.json"};
  EXPECT_EQ(files, expected);
}

TEST_F(RunCircuit, BagHoldsEveryTopic) {
  ASSERT_EQ(first_.status, 0) << first_.err;
  const double sim_s = jsonNumber(first_.last_line, "sim_s");
  const double ticks = jsonNumber(first_.last_line, "ticks");
  rosbag::Bag bag;
  bag.open(dir_ + "/a/run.bag", rosbag::bagmode::Read);
  rosbag::View view(bag);
  std::map<std::string, std::string> types;
  for (const rosbag::ConnectionInfo* c : view.getConnections()) types[c->topic] = c->datatype;
  const std::map<std::string, std::string> expected = {
      {"/laser/scan", "sensor_msgs/LaserScan"}, {"/odom", "nav_msgs/Odometry"},
      {"/ground_truth", "nav_msgs/Odometry"},   {"/tf", "tf2_msgs/TFMessage"},
      {"/tf_static", "tf2_msgs/TFMessage"},     {"/cmd_vel", "geometry_msgs/Twist"},
      {"/clock", "rosgraph_msgs/Clock"}};
  EXPECT_EQ(types, expected);

  std::map<std::string, int> counts;
  int finite = 0, beams = 0;
  ros::Time first_stamp, last_stamp;
  for (const rosbag::MessageInstance& m : view) {
    ++counts[m.getTopic()];
    if (m.getTopic() == "/laser/scan") {
      const auto scan = m.instantiate<sensor_msgs::LaserScan>();
      ASSERT_TRUE(scan);
      EXPECT_EQ(scan->header.frame_id, "laser_link");
      EXPECT_EQ(scan->ranges.size(), 360u);
      EXPECT_NEAR(scan->angle_min, -M_PI / 2, 1e-6);
      EXPECT_NEAR(scan->angle_increment, M_PI / 359.0, 1e-6);
      EXPECT_EQ(scan->header.stamp, m.getTime());
      for (float r : scan->ranges) {
        ++beams;
        finite += std::isfinite(r);
      }
    } else if (m.getTopic() == "/odom" || m.getTopic() == "/ground_truth") {
      const auto odom = m.instantiate<nav_msgs::Odometry>();
      ASSERT_TRUE(odom);
      EXPECT_EQ(odom->header.frame_id, m.getTopic() == "/odom" ? "odom" : "map");
      EXPECT_EQ(odom->child_frame_id, "base_link");
      if (counts[m.getTopic()] == 1) first_stamp = odom->header.stamp;
      last_stamp = odom->header.stamp;
    } else if (m.getTopic() == "/tf_static") {
      const auto tf = m.instantiate<tf2_msgs::TFMessage>();
      ASSERT_TRUE(tf);
      ASSERT_EQ(tf->transforms.size(), 1u);
      EXPECT_EQ(tf->transforms[0].header.frame_id, "base_link");
      EXPECT_EQ(tf->transforms[0].child_frame_id, "laser_link");
      EXPECT_NEAR(tf->transforms[0].transform.translation.z, 0.24, 1e-9);
    } else if (m.getTopic() == "/tf") {
      const auto tf = m.instantiate<tf2_msgs::TFMessage>();
      ASSERT_TRUE(tf);
      ASSERT_EQ(tf->transforms.size(), 1u);
      EXPECT_EQ(tf->transforms[0].header.frame_id, "odom");
      EXPECT_EQ(tf->transforms[0].child_frame_id, "base_link");
    }
  }
  bag.close();
  EXPECT_NEAR(counts["/laser/scan"], sim_s * 10.0, 2.0);
  EXPECT_EQ(counts["/laser/scan"], jsonNumber(first_.last_line, "scans"));
  EXPECT_EQ(counts["/odom"], ticks + 1);
  EXPECT_EQ(counts["/ground_truth"], ticks + 1);
  EXPECT_EQ(counts["/tf"], ticks + 1);
  EXPECT_EQ(counts["/clock"], ticks + 1);
  EXPECT_EQ(counts["/cmd_vel"], ticks);
  EXPECT_EQ(counts["/tf_static"], 1);
  EXPECT_EQ(first_stamp, ros::Time(1000.0));
  EXPECT_NEAR((last_stamp - first_stamp).toSec(), sim_s, 0.011);
  // A 20 x 8 m room seen with an 18 m LiDAR: nearly every beam returns.
  EXPECT_GT(finite, 0.95 * beams);
}

TEST_F(RunCircuit, SameSeedGivesIdenticalTrajectories) {
  ASSERT_EQ(first_.status, 0) << first_.err;
  const ProcessResult again = runCircuit("--seed 7 --out " + dir_ + "/b");
  ASSERT_EQ(again.status, 0) << again.err;
  for (const char* tum : {"ground_truth.tum", "odometry.tum"}) {
    EXPECT_EQ(readFile(dir_ + "/a/" + tum), readFile(dir_ + "/b/" + tum)) << tum;
  }
  EXPECT_FALSE(exists(dir_ + "/b/circuit.png"));  // only with --plot
  const ProcessResult other = runCircuit("--seed 8 --out " + dir_ + "/c");
  ASSERT_EQ(other.status, 0) << other.err;
  EXPECT_EQ(readFile(dir_ + "/a/ground_truth.tum"), readFile(dir_ + "/c/ground_truth.tum"));  // same course
  EXPECT_NE(readFile(dir_ + "/a/odometry.tum"), readFile(dir_ + "/c/odometry.tum"));          // other noise
}

TEST_F(RunCircuit, BadInputExitsWithStatusTwoAndWritesNothing) {
  const std::string dir = tempDir();
  const std::string sensors = dir + "/bad_sensors.yaml";
  std::ofstream(sensors) << "sensors:\n  - name: front\n    s: 0.36\n    fov_deg: 0\n";
  const std::string out = dir + "/out";
  ::mkdir(out.c_str(), 0755);
  const ProcessResult bad = runCircuit("--sensors " + sensors + " --out " + out);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("bad_sensors.yaml"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("fov_deg"), std::string::npos) << bad.err;
  EXPECT_TRUE(listDir(out).empty());

  // A directory that does not exist yet is not created.
  const std::string fresh = dir + "/never";
  for (const std::string& args :
       {std::string("--bogus"), std::string("--seed x"), std::string("--noise loud"), std::string("--world no_such_world"),
        std::string("--circuit ") + dir + "/no_such_circuit.yaml", std::string("--model ") + dir + "/no_model.yaml"}) {
    const ProcessResult r = runCircuit(args + " --out " + fresh);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
    EXPECT_FALSE(exists(fresh)) << args;
  }
}

}  // namespace
