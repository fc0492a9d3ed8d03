// slam_metrics_tool as a process: its JSON line and its refusal of bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "slam_plugins/relations.h"
#include "wheelchair_hw/test_scratch_dir.h"
#include "wheelchair_hw/tum_file.h"

namespace {

struct ToolRun {
  int status = -1;
  std::string out, err;
};

ToolRun tool(const std::string& args) {
  static const std::string dir = wheelchair_hw::testing::scratchDir();
  const std::string err_file = dir + "/stderr.txt";
  ToolRun r;
  FILE* pipe = ::popen((std::string(SLAM_METRICS_TOOL) + " " + args + " 2>" + err_file).c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0) r.out.append(buf, n);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  std::getline(in, r.err, '\0');
  return r;
}

}  // namespace

TEST(SlamMetricsTool, PrintsEveryMetric) {
  const std::string dir = wheelchair_hw::testing::scratchDir();
  std::vector<wheelchair_hw::StampedPose> gt, est;
  for (int k = 0; k <= 30; ++k) {
    gt.push_back({0.1 * k, {0.1 * k, 0, 0}});
    est.push_back({0.1 * k, {0.11 * k, 0, 0}});
  }
  wheelchair_hw::TumFile::write(dir + "/gt.tum", gt);
  wheelchair_hw::TumFile::write(dir + "/est.tum", est);
  slam_plugins::Relation rel;
  rel.t1 = 0.0;
  rel.t2 = 1.0;
  rel.motion = {1.0, 0, 0};
  slam_plugins::RelationsFile::write(dir + "/a.relations", {rel});
  const ToolRun r = tool("--gt " + dir + "/gt.tum --est " + dir + "/est.tum --relations " + dir + "/a.relations");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* key : {"\"relations_error\": {\"relations\": 1, \"used\": 1", "\"relative\": {\"relations\": 6",
                          "\"global\": {", "\"ate\": {", "\"objective\": {\"kind\": \"eq4_11\"", "\"est_poses\": 31"}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " in " << r.out;
  }
}

TEST(SlamMetricsTool, RefusesBadInput) {
  const std::string dir = wheelchair_hw::testing::scratchDir();
  wheelchair_hw::TumFile::write(dir + "/est.tum", {{0.0, {0, 0, 0}}});
  {
    std::ofstream f(dir + "/bad.relations");
    f << "0 1 1 0 0 0 0 0\n\n0 1 nan 0 0 0 0 0\n";
  }
  ToolRun r = tool("--est " + dir + "/est.tum --relations " + dir + "/bad.relations");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.relations: line 3"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  r = tool("--est " + dir + "/est.tum");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("usage"), std::string::npos) << r.err;
  r = tool("--est " + dir + "/est.tum --gt " + dir + "/est.tum --objective best");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown objective 'best'"), std::string::npos) << r.err;
  r = tool("--est " + dir + "/missing.tum --gt " + dir + "/est.tum");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("missing.tum"), std::string::npos) << r.err;
  r = tool("--est " + dir + "/est.tum --gt " + dir + "/est.tum --delta nan");
  EXPECT_EQ(r.status, 2);
}
