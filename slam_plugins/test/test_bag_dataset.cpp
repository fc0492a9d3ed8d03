// BagDataset and slam_eval on small bags written here: conversions, skipped
// scans with reasons, and refusal of unreadable input.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <sys/wait.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include "slam_plugins/bag_dataset.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/test_scratch_dir.h"

using slam_plugins::BagDataset;
using slam_plugins::Dataset;

namespace {
geometry_msgs::TransformStamped transform(const std::string& parent, const std::string& child, double t, double x,
                                          double yaw) {
  geometry_msgs::TransformStamped tf;
  tf.header.frame_id = parent;
  tf.header.stamp = ros::Time(t);
  tf.child_frame_id = child;
  tf.transform.translation.x = x;
  tf.transform.rotation.z = std::sin(yaw / 2);
  tf.transform.rotation.w = std::cos(yaw / 2);
  return tf;
}

sensor_msgs::LaserScan scan(double t, std::size_t beams = 5) {
  sensor_msgs::LaserScan s;
  s.header.stamp = ros::Time(t);
  s.header.frame_id = "laser";
  s.angle_min = -0.2f;
  s.angle_increment = 0.1f;
  s.angle_max = s.angle_min + s.angle_increment * 4;
  s.range_min = 0.1f;
  s.range_max = 30.0f;
  s.ranges.assign(beams, 2.0f);
  return s;
}

// A bag of scans at t = 100.0, 100.2, ... with odometry moving 0.1 m per 0.1 s.
std::string writeBag(const std::string& name, int scans) {
  const std::string path = wheelchair_hw::testing::scratchDir() + "/" + name;
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  tf2_msgs::TFMessage stat;
  stat.transforms.push_back(transform("base_link", "laser", 100.0, 0.3, 0.0));
  bag.write("/tf_static", ros::Time(100.0), stat);
  for (int i = 0; i <= 10 * scans; ++i) {
    const double t = 100.0 + 0.1 * i;
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(transform("odom", "base_link", t, 0.1 * i, 0.0));
    bag.write("/tf", ros::Time(t), tf);
  }
  for (int i = 0; i < scans; ++i) {
    const double t = 100.05 + 0.2 * i;
    sensor_msgs::LaserScan s = scan(t);
    if (i == 2) s.ranges.resize(9);       // count does not match the angles
    if (i == 3) s.ranges[1] = 35.0f;      // beyond range_max: no return
    if (i == 4) s.header.stamp = ros::Time(100.0);  // recorded in order, stamped in the past
    bag.write("/scan", ros::Time(t), s);
  }
  bag.close();
  return path;
}

int runTool(const std::string& args, const std::string& stdout_file = "/dev/null") {
  // stderr kept for a look with KEEP_TEST_OUTPUT=1.
  static const std::string log = wheelchair_hw::testing::scratchRoot() + "/slam_eval.stderr";
  const int status = std::system((std::string(SLAM_EVAL) + " " + args + " > " + stdout_file + " 2>> " + log).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

TEST(BagDataset, ReadsScansOdometryAndMounts) {
  ros::Time::init();
  const Dataset d = BagDataset::load(writeBag("small.bag", 6), {});
  // Scans 2 (bad count) and 4 (backwards) are skipped and counted with their reasons.
  ASSERT_EQ(d.scans.size(), 4u);
  EXPECT_EQ(d.skipped_scans, 2u);
  bool count_note = false, backwards_note = false;
  for (const std::string& n : d.notes) {
    count_note = count_note || n.find("range count") != std::string::npos;
    backwards_note = backwards_note || n.find("backwards") != std::string::npos;
  }
  EXPECT_TRUE(count_note);
  EXPECT_TRUE(backwards_note);
  // Mount from tf_static; odometry interpolated at the scan stamp (x = t - 100).
  EXPECT_NEAR(d.scans[0].mount.x, 0.3, 1e-9);
  EXPECT_EQ(d.scans[0].mount.name, "laser");
  EXPECT_NEAR(d.odometry[0].x, 0.05, 1e-6);
  EXPECT_NEAR(d.odometry[1].x, 0.25, 1e-6);
  // range_max readings become +inf.
  EXPECT_TRUE(std::isinf(d.scans[2].ranges[1]));
  EXPECT_FLOAT_EQ(d.scans[2].ranges[0], 2.0f);
  EXPECT_NEAR(d.duration(), 1.0, 1e-6);  // scans 0, 1, 3, 5: from 100.05 to 101.05
}

TEST(BagDataset, UnreadableInputIsAConfigError) {
  ros::Time::init();
  const std::string dir = wheelchair_hw::testing::scratchDir();
  std::ofstream(dir + "/text.bag") << "not a bag at all";
  EXPECT_THROW(BagDataset::load(dir + "/text.bag", {}), wheelchair_hw::ConfigError);
  EXPECT_THROW(BagDataset::load(dir + "/missing.bag", {}), wheelchair_hw::ConfigError);
  // A bag cut in half.
  const std::string whole = writeBag("whole.bag", 6);
  std::ifstream in(whole, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir + "/cut.bag", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_THROW(BagDataset::load(dir + "/cut.bag", {}), wheelchair_hw::ConfigError);
}

TEST(SlamEval, BadInputExitsWithStatusTwoAndWritesNothing) {
  const std::string dir = wheelchair_hw::testing::scratchDir();
  std::ofstream(dir + "/text.bag") << "not a bag";
  EXPECT_EQ(runTool("--plugin likelihood_field --bag " + dir + "/text.bag --out " + dir + "/o1"), 2);
  EXPECT_EQ(runTool("--plugin no_such --bag " + dir + "/text.bag --out " + dir + "/o2"), 2);
  EXPECT_EQ(runTool("--bag " + dir + "/text.bag"), 2);  // no --out
  EXPECT_EQ(runTool("--plugin likelihood_field --bag x.bag --out " + dir + "/o3 --max-range -1"), 2);
  const std::string good = writeBag("good.bag", 6);
  std::ofstream(dir + "/bad.relations") << "1 2 3\n";
  EXPECT_EQ(runTool("--plugin likelihood_field --bag " + good + " --relations " + dir + "/bad.relations --out " + dir + "/o4"), 2);
  for (const char* o : {"/o1", "/o2", "/o3", "/o4"}) {
    struct stat st;
    EXPECT_NE(::stat((dir + o).c_str(), &st), 0) << o << " was created";
  }
  EXPECT_EQ(runTool("--plugin likelihood_field --bag " + good + " --out " + dir + "/ok"), 0);
}

TEST(SlamEval, LastLineHasTheDocumentedKeysWithWallAndCpuTime) {
  const std::string dir = wheelchair_hw::testing::scratchDir();
  const std::string good = writeBag("keys.bag", 6);
  ASSERT_EQ(runTool("--plugin likelihood_field --bag " + good + " --out " + dir + "/o", dir + "/stdout.txt"), 0);
  std::ifstream in(dir + "/stdout.txt");
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  for (const char* key : {"plugin", "dataset", "trans_mean", "trans_std", "rot_mean_deg", "rot_std_deg", "trans_sq",
                          "rot_sq", "relations_used", "relations_skipped", "data_s", "wall_s", "rtf", "cpu_s",
                          "rtf_cpu", "peak_rss_mb"}) {
    EXPECT_NE(last.find("\"" + std::string(key) + "\": "), std::string::npos) << key << " missing in " << last;
  }
  // CPU seconds are a number, never negative (the run may take less than a tick).
  const std::size_t at = last.find("\"cpu_s\": ");
  ASSERT_NE(at, std::string::npos);
  const double cpu_s = std::strtod(last.c_str() + at + 9, nullptr);
  EXPECT_GE(cpu_s, 0.0) << last;
}
