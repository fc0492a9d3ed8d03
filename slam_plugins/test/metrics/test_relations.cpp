// RelationsFile parsing and errors, Relation order helpers, and the real
// Freiburg relations files (skipped when the dataset is not there).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <string>

#include "slam_plugins/relations.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/test_scratch_dir.h"

using slam_plugins::Relation;
using slam_plugins::RelationsFile;

namespace {

// The message of the ConfigError `text` raises ("" if none).
std::string parseError(const std::string& text) {
  try {
    RelationsFile::parse(text, "my.relations");
  } catch (const wheelchair_hw::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RelationsFile, ParsesFieldsAndSkipsBlankAndCommentLines) {
  const auto r = RelationsFile::parse(
      "# header\n"
      "\n"
      "   \t\n"
      "10.5 11.0 0.3 -0.1 0.7 0.01 0.02 0.25\n"
      "  # indented comment\n"
      "11.0 12.0 1e-1 2E-2 0 0 0 -0.5\r\n",
      "x");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_DOUBLE_EQ(r[0].t1, 10.5);
  EXPECT_DOUBLE_EQ(r[0].t2, 11.0);
  EXPECT_DOUBLE_EQ(r[0].motion.x, 0.3);
  EXPECT_DOUBLE_EQ(r[0].motion.y, -0.1);
  EXPECT_DOUBLE_EQ(r[0].motion.theta, 0.25);  // z, roll, pitch parsed and ignored
  EXPECT_EQ(r[0].line, 4);
  EXPECT_DOUBLE_EQ(r[1].motion.x, 0.1);
  EXPECT_DOUBLE_EQ(r[1].motion.y, 0.02);
  EXPECT_DOUBLE_EQ(r[1].motion.theta, -0.5);
  EXPECT_EQ(r[1].line, 6);
}

TEST(RelationsFile, WrapsYaw) {
  const auto r = RelationsFile::parse("0 1 0 0 0 0 0 4.0\n", "x");
  EXPECT_NEAR(r[0].motion.theta, 4.0 - 2 * M_PI, 1e-12);
}

TEST(RelationsFile, NanLineNamesFileLineAndField) {
  const std::string msg = parseError("# c\n\n1 2 0 0 0 0 0 0\n1 2 nan 0 0 0 0 0\n");
  EXPECT_NE(msg.find("my.relations"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("field x"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
}

TEST(RelationsFile, NanInIgnoredFieldsAndInfAreErrorsToo) {
  EXPECT_NE(parseError("1 2 0 0 NaN 0 0 0\n").find("line 1"), std::string::npos);
  EXPECT_NE(parseError("1 2 0 0 0 0 0 0\n1 inf 0 0 0 0 0 0\n").find("line 2"), std::string::npos);
  EXPECT_NE(parseError("1 2 0 0 0 0 0 -inf\n").find("field yaw"), std::string::npos);
}

TEST(RelationsFile, MalformedLinesAreErrors) {
  std::string msg = parseError("1 2 0 0 0 0 0\n");
  EXPECT_NE(msg.find("line 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("got 7"), std::string::npos) << msg;
  msg = parseError("1 2 0 0 0 0 0 0 9\n");
  EXPECT_NE(msg.find("got 9"), std::string::npos) << msg;
  msg = parseError("\n\n1 2 0.1x 0 0 0 0 0\n");
  EXPECT_NE(msg.find("line 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'0.1x' is not a number"), std::string::npos) << msg;
  msg = parseError("1 2 0 0 0 0 0 0 # trailing comment\n");
  EXPECT_NE(msg.find("line 1"), std::string::npos) << msg;
}

TEST(RelationsFile, MissingFileNamesPath) {
  try {
    RelationsFile::read("/nonexistent/x.relations");
    FAIL() << "no error";
  } catch (const wheelchair_hw::ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/x.relations");
  }
}

TEST(RelationsFile, WriteReadRoundTrip) {
  const std::string path = wheelchair_hw::testing::scratchDir() + "/a.relations";
  std::vector<Relation> in(2);
  in[0].t1 = 976052905.167303;
  in[0].t2 = 976052911.885496;
  in[0].motion = {-0.05699, -0.12843, -1.68221};
  in[1].t1 = 5.0;
  in[1].t2 = 4.5;
  in[1].motion = {0.3, 0.0, 0.1};
  RelationsFile::write(path, in);
  const auto out = RelationsFile::read(path);
  ASSERT_EQ(out.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(out[i].t1, in[i].t1, 1e-6);
    EXPECT_NEAR(out[i].t2, in[i].t2, 1e-6);
    EXPECT_NEAR(out[i].motion.x, in[i].motion.x, 1e-9);
    EXPECT_NEAR(out[i].motion.y, in[i].motion.y, 1e-9);
    EXPECT_NEAR(out[i].motion.theta, in[i].motion.theta, 1e-9);
    EXPECT_EQ(out[i].line, i + 1);
  }
  EXPECT_TRUE(out[1].reversed());
}

TEST(Relation, TimeOrderedSwapsStampsAndInvertsTheMotion) {
  Relation r;
  r.t1 = 7.0;
  r.t2 = 6.5;
  r.motion = {0.34, -0.03, -0.14};
  ASSERT_TRUE(r.reversed());
  const Relation f = r.timeOrdered();
  EXPECT_FALSE(f.reversed());
  EXPECT_DOUBLE_EQ(f.t1, 6.5);
  EXPECT_DOUBLE_EQ(f.t2, 7.0);
  const auto identity = r.motion * f.motion;  // δ ⊕ δ⁻¹
  EXPECT_NEAR(identity.x, 0.0, 1e-15);
  EXPECT_NEAR(identity.y, 0.0, 1e-15);
  EXPECT_NEAR(identity.theta, 0.0, 1e-15);
  // Already in time order: unchanged.
  const Relation g = f.timeOrdered();
  EXPECT_DOUBLE_EQ(g.t1, f.t1);
  EXPECT_DOUBLE_EQ(g.motion.x, f.motion.x);
}

// The real files: counts from SOURCES.md, the intel lines with t2 < t1.
TEST(RelationsFile, FreiburgBenchmarkFiles) {
  const std::string dir = std::string(DATASETS_DIR) + "/freiburg_slam_benchmark/data/";
  struct stat st;
  if (::stat(dir.c_str(), &st) != 0) GTEST_SKIP() << dir << " not there";
  const std::pair<const char*, std::size_t> files[] = {
      {"aces", 1279}, {"intel", 2984}, {"mit-csail", 1172}, {"mit-killian", 4677}};
  for (const auto& f : files) {
    const auto r = RelationsFile::read(dir + f.first + ".relations");
    EXPECT_EQ(r.size(), f.second) << f.first;
    std::size_t reversed = 0;
    for (const auto& rel : r) reversed += rel.reversed() ? 1 : 0;
    if (std::string(f.first) == "intel") {
      EXPECT_EQ(reversed, 6u);
    }
  }
}
