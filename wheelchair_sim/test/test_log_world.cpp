#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "wheelchair_hw/test_scratch_dir.h"
#include "wheelchair_hw/config_error.h"
#include "wheelchair_sim/carmen_log.h"
#include "wheelchair_sim/log_world_builder.h"
#include "wheelchair_hw/map_file.h"
#include "wheelchair_sim/obstacle_grid.h"
#include "wheelchair_sim/ray_caster.h"

using namespace wheelchair_sim;
using wheelchair_hw::ConfigError;
using wheelchair_hw::Pose2D;

namespace {

const std::string& tempDir() { return wheelchair_hw::testing::scratchRoot(); }

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

void writeGzip(const std::string& path, const std::string& text) {
  gzFile f = gzopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
  ASSERT_EQ(gzclose(f), Z_OK);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool exists(const std::string& path) { return ::access(path.c_str(), F_OK) == 0; }

// A FLASER line as CARMEN writes it.
std::string flaser(const std::vector<double>& ranges, const Pose2D& pose, double stamp) {
  std::ostringstream s;
  s.precision(10);
  s << "FLASER " << ranges.size();
  for (double r : ranges) s << " " << r;
  s << " " << pose.x << " " << pose.y << " " << pose.theta << " " << pose.x + 1.0 << " " << pose.y - 1.0 << " "
    << pose.theta << " " << stamp << " testhost " << stamp + 0.001 << "\n";
  return s.str();
}

// Range from (x, y) along angle a to the inside of the axis-aligned box
// [x0, x1] x [y0, y1] that contains the point.
double boxRange(double x, double y, double a, double x0, double y0, double x1, double y1) {
  const double dx = std::cos(a), dy = std::sin(a);
  double t = std::numeric_limits<double>::infinity();
  if (dx > 1e-12) t = std::min(t, (x1 - x) / dx);
  if (dx < -1e-12) t = std::min(t, (x0 - x) / dx);
  if (dy > 1e-12) t = std::min(t, (y1 - y) / dy);
  if (dy < -1e-12) t = std::min(t, (y0 - y) / dy);
  return t;
}

// The room of the ray-tracing tests: walls on x = 0, 8 and y = 0, 5 (m).
constexpr double kRoomX1 = 8.0, kRoomY1 = 5.0;

// A robot driving a loop through the room with a 180-beam FLASER, as a log.
std::string roomLog(double first_x = 1.5, double first_y = 1.5) {
  std::string text = "# message formats defined: PARAM SYNC ODOM FLASER\nPARAM robot_use_laser on nohost 0\n";
  std::vector<Pose2D> poses = {{first_x, first_y, 0.3}};
  for (int k = 0; k < 24; ++k) {
    const double phi = 2.0 * M_PI * k / 24.0;
    poses.emplace_back(4.0 + 2.5 * std::cos(phi), 2.5 + 1.3 * std::sin(phi), phi + M_PI / 2.0);
  }
  double stamp = 10.0;
  for (const Pose2D& p : poses) {
    std::vector<double> ranges;
    const int n = 180;
    for (int i = 0; i < n; ++i) {
      const double a = p.theta - M_PI / 2.0 + i * M_PI / n;
      // Logged with 2 decimals, as in the radish logs.
      ranges.push_back(std::round(100.0 * boxRange(p.x, p.y, a, 0.0, 0.0, kRoomX1, kRoomY1)) / 100.0);
    }
    text += "ODOM 0 0 0 0 0 0 " + std::to_string(stamp) + " testhost 0\n";
    text += flaser(ranges, p, stamp);
    text += "NEFF 30\n";
    stamp += 0.5;
  }
  return text;
}

// Rays cast from (x, y) every 0.5 degrees that hit nothing within 100 m.
int escapingRays(const RayCaster& caster, double x, double y) {
  int n = 0;
  for (int k = 0; k < 720; ++k) n += std::isinf(caster.cast(x, y, k * M_PI / 360.0, 100.0)) ? 1 : 0;
  return n;
}

// Expects reading `path` to fail naming the file and "line <line>" and
// containing `fragment`.
void expectLineError(const std::string& path, int line, const std::string& fragment) {
  try {
    CarmenLog::read(path);
    ADD_FAILURE() << "no error reading " << path;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), "line " + std::to_string(line)) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

struct RunResult {
  int status = -1;
  std::string out, err;
};

// Runs build_world with the arguments (shell-quoted by the caller).
RunResult runBuildWorld(const std::string& args) {
  const std::string out = tempDir() + "/run.out", err = tempDir() + "/run.err";
  const std::string cmd = std::string(BUILD_WORLD) + " " + args + " >" + out + " 2>" + err;
  const int raw = std::system(cmd.c_str());
  RunResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = readFile(out);
  r.err = readFile(err);
  return r;
}

}  // namespace

TEST(CarmenLog, ParsesFlaserAndSkipsEverythingElse) {
  const std::string path = tempDir() + "/small.log";
  std::string text =
      "# CARMEN Logfile\n"
      "# message formats defined: PARAM SYNC ODOM FLASER\n"
      "PARAM robot_frontlaser_offset 0.0 nohost 0\n"
      "\n"
      "ODOM 0.1 0.2 0.3 0 0 0 1.0 host 1.0\n";
  text += flaser({1.0, 2.5, 81.91, 0.0}, {1.5, -2.0, 0.25}, 12.5);  // line 6
  text += "NEFF 15.2\n";
  text += "FLASER 3 1 2 3 4 5 6 7 8 9 10\r\n";  // line 8, CRLF, without host and logger stamp
  text += "SYNC whatever\n";
  text += "FLASER 181";
  for (int i = 0; i < 181; ++i) text += " 3.5";
  text += " 0 0 0 0 0 0 20 h 20";  // line 10, no newline at the end
  writeText(path, text);

  const CarmenLog log = CarmenLog::read(path);
  EXPECT_EQ(log.path(), path);
  EXPECT_EQ(log.lineCount(), 10);
  EXPECT_EQ(log.skippedLines(), 7);
  ASSERT_EQ(log.scans().size(), 3u);

  const CarmenLog::Scan& a = log.scans()[0];
  EXPECT_EQ(a.line, 6);
  ASSERT_EQ(a.ranges.size(), 4u);
  EXPECT_FLOAT_EQ(a.ranges[0], 1.0f);
  EXPECT_FLOAT_EQ(a.ranges[1], 2.5f);
  EXPECT_FLOAT_EQ(a.ranges[2], 81.91f);  // no-return readings are kept as logged
  EXPECT_FLOAT_EQ(a.ranges[3], 0.0f);
  EXPECT_DOUBLE_EQ(a.pose.x, 1.5);
  EXPECT_DOUBLE_EQ(a.pose.y, -2.0);
  EXPECT_DOUBLE_EQ(a.pose.theta, 0.25);
  EXPECT_DOUBLE_EQ(a.odom.x, 2.5);
  EXPECT_DOUBLE_EQ(a.odom.y, -3.0);
  EXPECT_DOUBLE_EQ(a.stamp, 12.5);
  // An even count stops one step short of +90 degrees.
  EXPECT_DOUBLE_EQ(a.angle_min, -M_PI / 2);
  EXPECT_DOUBLE_EQ(a.angle_increment, M_PI / 4);

  const CarmenLog::Scan& b = log.scans()[1];
  EXPECT_EQ(b.line, 8);
  EXPECT_DOUBLE_EQ(b.angle_increment, M_PI / 2);  // odd: -90, 0, +90 degrees
  EXPECT_DOUBLE_EQ(b.pose.x, 4.0);
  EXPECT_DOUBLE_EQ(b.odom.theta, 9.0);
  EXPECT_DOUBLE_EQ(b.stamp, 10.0);

  const CarmenLog::Scan& c = log.scans()[2];
  EXPECT_EQ(c.line, 10);
  ASSERT_EQ(c.ranges.size(), 181u);
  EXPECT_NEAR(c.angle(0), -M_PI / 2, 1e-12);
  EXPECT_NEAR(c.angle(90), 0.0, 1e-12);
  EXPECT_NEAR(c.angle(180), M_PI / 2, 1e-12);
}

TEST(CarmenLog, GzipReadsLikePlainText) {
  const std::string text = roomLog();
  const std::string plain = tempDir() + "/room.log", gz = tempDir() + "/room.log.gz";
  writeText(plain, text);
  writeGzip(gz, text);
  ASSERT_NE(readFile(gz).substr(0, 2), text.substr(0, 2));  // really compressed
  const CarmenLog a = CarmenLog::read(plain), b = CarmenLog::read(gz);
  ASSERT_EQ(a.scans().size(), 25u);
  ASSERT_EQ(b.scans().size(), a.scans().size());
  EXPECT_EQ(b.lineCount(), a.lineCount());
  for (std::size_t k = 0; k < a.scans().size(); ++k) {
    EXPECT_EQ(b.scans()[k].line, a.scans()[k].line);
    EXPECT_EQ(b.scans()[k].ranges, a.scans()[k].ranges);
    EXPECT_EQ(b.scans()[k].pose.theta, a.scans()[k].pose.theta);
  }
}

TEST(CarmenLog, LinesLongerThanTheReadBuffer) {
  // 20000 readings make a line of about 140 KB, longer than one gzgets call reads.
  std::vector<double> ranges(20000);
  for (std::size_t i = 0; i < ranges.size(); ++i) ranges[i] = 1.0 + 0.0001 * static_cast<double>(i);
  const std::string text = "PARAM a b c d\n" + flaser(ranges, {1, 2, 3}, 5.0) + flaser({1, 2}, {4, 5, 6}, 6.0);
  ASSERT_GT(text.size(), 130000u);
  const std::string path = tempDir() + "/long.log.gz";
  writeGzip(path, text);
  const CarmenLog log = CarmenLog::read(path);
  ASSERT_EQ(log.scans().size(), 2u);
  ASSERT_EQ(log.scans()[0].ranges.size(), 20000u);
  EXPECT_FLOAT_EQ(log.scans()[0].ranges[19999], static_cast<float>(1.0 + 0.0001 * 19999));
  EXPECT_EQ(log.scans()[1].line, 3);
  EXPECT_DOUBLE_EQ(log.scans()[1].pose.x, 4.0);
}

TEST(CarmenLog, RobotLaser1AndPreferenceForFlaser) {
  // type start fov res max acc rem n r.. m e.. laser(3) robot(3) tv rv fs ss ta ts host lts
  const std::string robot_laser =
      "ROBOTLASER1 0 -1.0 2.0 0.5 50 0.01 0 5 1 2 3 4 5 2 7 8 0.5 0.6 0.7 0.1 0.2 0.3 0 0 0 0 0 42.0 h 42.1\n";
  const std::string only = tempDir() + "/robotlaser.log";
  writeText(only, "PARAM x y\n" + robot_laser);
  const CarmenLog a = CarmenLog::read(only);
  ASSERT_EQ(a.scans().size(), 1u);
  const CarmenLog::Scan& s = a.scans()[0];
  EXPECT_EQ(s.line, 2);
  EXPECT_EQ(s.ranges, (std::vector<float>{1, 2, 3, 4, 5}));
  EXPECT_DOUBLE_EQ(s.angle_min, -1.0);
  EXPECT_DOUBLE_EQ(s.angle_increment, 0.5);
  EXPECT_DOUBLE_EQ(s.pose.x, 0.5);
  EXPECT_DOUBLE_EQ(s.pose.theta, 0.7);
  EXPECT_DOUBLE_EQ(s.odom.x, 0.1);
  EXPECT_DOUBLE_EQ(s.stamp, 42.0);

  // With both messages in one log only FLASER counts (no scan twice).
  const std::string both = tempDir() + "/both.log";
  writeText(both, robot_laser + flaser({1, 2, 3}, {9, 9, 0}, 1.0) + robot_laser);
  const CarmenLog b = CarmenLog::read(both);
  ASSERT_EQ(b.scans().size(), 1u);
  EXPECT_DOUBLE_EQ(b.scans()[0].pose.x, 9.0);
  EXPECT_EQ(b.skippedLines(), 2);

  const std::string bad = tempDir() + "/robotlaser_bad.log";
  writeText(bad, "# c\n" + robot_laser.substr(0, robot_laser.find(" 42.0")) + "\n");
  expectLineError(bad, 2, "ROBOTLASER1: expected at least");
}

TEST(CarmenLog, MalformedLinesNameTheFileAndLine) {
  const std::string good = flaser({1, 2, 3}, {0, 0, 0}, 1.0);
  struct Case {
    std::string line;
    std::string fragment;
  };
  const std::vector<Case> cases = {
      {"FLASER 3 1 2 3 0 0 0 0 0\n", "expected at least 12 fields for 3 readings, got 10"},
      {"FLASER 3 1 x 3 0 0 0 0 0 0 1 h 1\n", "reading 1 is 'x', not a number"},
      {"FLASER 3 1 nan 3 0 0 0 0 0 0 1 h 1\n", "reading 1 is 'nan', not a finite number"},
      {"FLASER 3 1 -2 3 0 0 0 0 0 0 1 h 1\n", "reading 1 is negative"},
      {"FLASER 3 1 2 3 0 inf 0 0 0 0 1 h 1\n", "pose y is 'inf'"},
      {"FLASER 3 1 2 3 0 0 0 0 0 0 1 h 1 5 6\n", "expected at most 14 fields, got 16"},
      {"FLASER three 1 2 3\n", "number of readings is 'three'"},
      {"FLASER -3 1 2 3\n", "number of readings is '-3'"},
      {"FLASER 1 5 0 0 0 0 0 0 1 h 1\n", "needs at least 2 readings"},
      {"FLASER\n", "expected at least 2 fields"},
      {"FLASER 3 1 2 3 0 0 0 0 0 0 1 h later\n", "logger timestamp is 'later'"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string path = tempDir() + "/bad" + std::to_string(k) + ".log";
    writeText(path, "# header\n" + good + cases[k].line + good);
    SCOPED_TRACE(cases[k].line);
    expectLineError(path, 3, "FLASER: " + cases[k].fragment);
  }
  // The same in a gzip file.
  const std::string gz = tempDir() + "/bad.log.gz";
  writeGzip(gz, good + good + good + "FLASER 2 1 x 0 0 0 0 0 0 1 h 1\n");
  expectLineError(gz, 4, "reading 1 is 'x'");
}

TEST(CarmenLog, UnreadableFiles) {
  const std::string missing = tempDir() + "/does_not_exist.log.gz";
  try {
    CarmenLog::read(missing);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), missing);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
  // A gzip file cut in the middle: the error names the line where reading stopped.
  std::string text;
  for (int k = 0; k < 40; ++k) text += roomLog();
  const std::string whole = tempDir() + "/whole.log.gz", cut = tempDir() + "/cut.log.gz";
  writeGzip(whole, text);
  const std::string bytes = readFile(whole);
  writeText(cut, bytes.substr(0, bytes.size() / 2));
  try {
    CarmenLog::read(cut);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), cut);
    EXPECT_EQ(e.key().rfind("line ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("read error"), std::string::npos) << e.what();
  }
}

TEST(LogWorldBuilder, ClosingFillsGapsOfUpToTwoRadiusCells) {
  const int w = 20, h = 9;
  std::vector<uint8_t> img(w * h, 0);
  auto at = [&](std::vector<uint8_t>& v, int x, int y) -> uint8_t& { return v[y * w + x]; };
  // Row 4: a wall from x = 0 to 19 with gaps of 2 cells (x = 4, 5) and 3 cells (x = 10..12).
  for (int x = 0; x < w; ++x) at(img, x, 4) = (x == 4 || x == 5 || (x >= 10 && x <= 12)) ? 0 : 1;
  at(img, 16, 0) = 1;  // a lone cell at the border, 3 cells from the wall
  std::vector<uint8_t> r1 = LogWorldBuilder::close(img, w, h, 1);
  for (int x = 0; x < w; ++x) EXPECT_EQ(at(r1, x, 4), (x >= 10 && x <= 12) ? 0 : 1) << "x " << x;
  // The wall keeps its thickness, the lone cell stays alone.
  for (int y : {1, 2, 3, 5}) {
    for (int x = 0; x < w; ++x) EXPECT_EQ(at(r1, x, y), 0) << x << ", " << y;
  }
  int set = 0;
  for (uint8_t v : r1) set += v;
  EXPECT_EQ(set, w - 3 + 1);

  std::vector<uint8_t> r2 = LogWorldBuilder::close(img, w, h, 2);
  for (int x = 0; x < w; ++x) EXPECT_EQ(at(r2, x, 4), 1) << "x " << x;
  EXPECT_EQ(LogWorldBuilder::close(img, w, h, 0), img);
  // Closing only adds: every input cell survives, also at the border.
  for (int r = 1; r <= 3; ++r) {
    const auto c = LogWorldBuilder::close(img, w, h, r);
    for (std::size_t i = 0; i < img.size(); ++i) EXPECT_GE(c[i], img[i]);
  }
}

TEST(LogWorldBuilder, RejectsBadOptionsAndEmptyInput) {
  LogWorldBuilder::Options o;
  o.resolution = std::nan("");
  EXPECT_THROW(LogWorldBuilder{o}, std::invalid_argument);
  o = LogWorldBuilder::Options();
  o.max_range = 0.0;
  EXPECT_THROW(LogWorldBuilder{o}, std::invalid_argument);
  o = LogWorldBuilder::Options();
  o.free_ratio = 0.5;  // above occupied_ratio
  EXPECT_THROW(LogWorldBuilder{o}, std::invalid_argument);

  const LogWorldBuilder builder;
  EXPECT_THROW(builder.build({}), std::invalid_argument);
  CarmenLog::Scan s;
  s.ranges = {0.0f, 81.91f};  // invalid and no-return only
  s.angle_increment = 0.1;
  EXPECT_THROW(builder.build({s}), std::invalid_argument);
}

TEST(LogWorldBuilder, TracesTheWallsOfARoom) {
  const std::string path = tempDir() + "/room_trace.log.gz";
  writeGzip(path, roomLog());
  const CarmenLog log = CarmenLog::read(path);
  const LogWorldBuilder::Result r = LogWorldBuilder().build(log.scans());
  const wheelchair_hw::OccupancyGrid& g = r.grid;
  EXPECT_EQ(r.scans_used, 25u);
  EXPECT_EQ(r.beams_hit, 25u * 180u);
  // The grid covers the room plus the 1 m margin.
  EXPECT_NEAR(g.originX(), -1.0, 0.051);
  EXPECT_NEAR(g.originY(), -1.0, 0.051);
  // (the ranges are rounded to 1 cm, so the extent may grow by a cell or two)
  EXPECT_GE(g.width() * g.resolution(), kRoomX1 + 2.0 - 1e-9);
  EXPECT_LE(g.width() * g.resolution(), kRoomX1 + 2.0 + 0.1 + 1e-9);
  EXPECT_GE(g.height() * g.resolution(), kRoomY1 + 2.0 - 1e-9);
  EXPECT_LE(g.height() * g.resolution(), kRoomY1 + 2.0 + 0.1 + 1e-9);

  // Distance (in cells) from a cell centre to the nearest wall line.
  auto wallDistance = [&](int cx, int cy) {
    const double x = g.centreX(cx), y = g.centreY(cy);
    const double d = std::min(std::min(std::fabs(x), std::fabs(x - kRoomX1)), std::min(std::fabs(y), std::fabs(y - kRoomY1)));
    const bool inside = x > 0 && x < kRoomX1 && y > 0 && y < kRoomY1;
    return inside ? d / g.resolution() : -d / g.resolution();
  };
  int occupied = 0, interior = 0, interior_free = 0;
  for (int cy = 0; cy < g.height(); ++cy) {
    for (int cx = 0; cx < g.width(); ++cx) {
      const double d = wallDistance(cx, cy);
      const int8_t v = g.at(cx, cy);
      if (v == wheelchair_hw::OccupancyGrid::kOccupied) {
        ++occupied;
        EXPECT_LE(std::fabs(d), 1.0) << "occupied cell off the walls at " << g.centreX(cx) << ", " << g.centreY(cy);
      }
      if (d > 1.0) {
        ++interior;
        interior_free += v == wheelchair_hw::OccupancyGrid::kFree ? 1 : 0;
      }
      if (d < -1.0) {
        EXPECT_EQ(v, wheelchair_hw::OccupancyGrid::kUnknown) << "outside the room at " << cx << ", " << cy;
      }
    }
  }
  EXPECT_EQ(interior_free, interior);
  EXPECT_EQ(r.occupied_cells, static_cast<std::size_t>(occupied));
  // Every 5 cm along each wall there is an occupied cell within one cell.
  auto occupiedNear = [&](double x, double y) {
    int cx = 0, cy = 0;
    g.cellOf(x, y, cx, cy);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (g.inside(cx + dx, cy + dy) && g.at(cx + dx, cy + dy) == wheelchair_hw::OccupancyGrid::kOccupied) return true;
      }
    }
    return false;
  };
  for (double s = 0.0; s <= kRoomX1; s += 0.05) {
    EXPECT_TRUE(occupiedNear(s, 0.0)) << "bottom wall at x " << s;
    EXPECT_TRUE(occupiedNear(s, kRoomY1)) << "top wall at x " << s;
  }
  for (double s = 0.0; s <= kRoomY1; s += 0.05) {
    EXPECT_TRUE(occupiedNear(0.0, s)) << "left wall at y " << s;
    EXPECT_TRUE(occupiedNear(kRoomX1, s)) << "right wall at y " << s;
  }

  // The simulated LiDAR sees the room: from anywhere inside no ray escapes,
  // and ranges match the room's geometry within a cell.
  const ObstacleGrid obstacles(g);
  const RayCaster caster(obstacles);
  for (double x = 0.5; x < kRoomX1; x += 0.75) {
    for (double y = 0.5; y < kRoomY1; y += 0.75) {
      EXPECT_EQ(escapingRays(caster, x, y), 0) << "from " << x << ", " << y;
      // Between the room shrunk and grown by one cell.
      const double c = g.resolution() + 1e-9;
      for (int k = 0; k < 72; ++k) {
        const double a = k * M_PI / 36 + 0.01;
        const double range = caster.cast(x, y, a, 100.0);
        EXPECT_GE(range, boxRange(x, y, a, c, c, kRoomX1 - c, kRoomY1 - c)) << x << ", " << y << " angle " << a;
        EXPECT_LE(range, boxRange(x, y, a, -c, -c, kRoomX1 + c, kRoomY1 + c)) << x << ", " << y << " angle " << a;
      }
    }
  }

  // The first pose has clearance: it is the start.
  ASSERT_TRUE(r.has_start);
  EXPECT_EQ(r.start_scan, 0u);
  EXPECT_DOUBLE_EQ(r.start.x, 1.5);
  EXPECT_DOUBLE_EQ(r.start.y, 1.5);
  EXPECT_DOUBLE_EQ(r.start.theta, 0.3);
  EXPECT_NEAR(r.start_clearance, 1.5, 0.1);
}

TEST(LogWorldBuilder, StartSkipsPosesNearAWall) {
  // The log starts 0.3 m from the left wall: the start is the next pose, the
  // first of the loop, which has room.
  const CarmenLog log = [] {
    const std::string path = tempDir() + "/room_near_wall.log";
    writeText(path, roomLog(0.3, 2.5));
    return CarmenLog::read(path);
  }();
  const LogWorldBuilder::Result r = LogWorldBuilder().build(log.scans());
  ASSERT_TRUE(r.has_start);
  EXPECT_EQ(r.start_scan, 1u);
  EXPECT_DOUBLE_EQ(r.start.x, log.scans()[1].pose.x);
  EXPECT_DOUBLE_EQ(r.start.y, log.scans()[1].pose.y);
  EXPECT_GE(r.start_clearance, 0.5);
  EXPECT_GE(ObstacleGrid(r.grid).clearance(r.start.x, r.start.y), 0.5);

  // Demanding more clearance than any pose has: the freest pose.
  LogWorldBuilder::Options o;
  o.start_clearance = 10.0;
  const LogWorldBuilder::Result q = LogWorldBuilder(o).build(log.scans());
  ASSERT_TRUE(q.has_start);
  const ObstacleGrid obstacles(q.grid);
  for (const CarmenLog::Scan& s : log.scans()) EXPECT_LE(obstacles.clearance(s.pose.x, s.pose.y), q.start_clearance);
}

TEST(LogWorldBuilder, ClosingSealsSparselyHitWalls) {
  // One beam per wall point, every third cell along the walls of a 6 x 4 m
  // room: each wall has gaps of two cells. Without the closing rays escape
  // through them; with it none does.
  const double res = 0.05, x1 = 6.0, y1 = 4.0;
  const Pose2D laser(3.0, 2.0, 0.0);
  std::vector<CarmenLog::Scan> scans;
  auto beamTo = [&](double x, double y) {
    CarmenLog::Scan s;
    s.pose = laser;
    s.angle_min = std::atan2(y - laser.y, x - laser.x);
    s.angle_increment = 1.0;
    s.ranges = {static_cast<float>(std::hypot(x - laser.x, y - laser.y))};
    scans.push_back(s);
  };
  // Wall cell centres at 0.025 + k * 0.05 (the grid origin is a multiple of 5 cm).
  const int nx = static_cast<int>(std::lround(x1 / res)), ny = static_cast<int>(std::lround(y1 / res));
  for (int k = 0; k <= nx; k += 3) {
    beamTo(0.025 + k * res, 0.025);
    beamTo(0.025 + k * res, y1 + 0.025);
  }
  for (int k = 0; k <= ny; k += 3) {
    beamTo(0.025, 0.025 + k * res);
    beamTo(x1 + 0.025, 0.025 + k * res);
  }
  beamTo(x1 + 0.025, y1 + 0.025);  // the last corner

  LogWorldBuilder::Options open;
  open.closing_radius = 0;
  const LogWorldBuilder::Result without = LogWorldBuilder(open).build(scans);
  const LogWorldBuilder::Result with = LogWorldBuilder().build(scans);
  EXPECT_EQ(without.closed_cells, 0u);
  EXPECT_GT(with.closed_cells, 0u);
  EXPECT_EQ(with.occupied_cells, without.occupied_cells + with.closed_cells);

  // The walls by themselves: unknown cells (outside) let rays through here, as if the walls were
  // all that held them (the simulator's default, unknown as obstacle, would hide the gaps).
  const ObstacleGrid leaky(without.grid, ObstacleGrid::Unknown::kFree), sealed(with.grid, ObstacleGrid::Unknown::kFree);
  const RayCaster leaky_caster(leaky), sealed_caster(sealed);
  int leaks = 0;
  for (double x = 0.5; x < x1; x += 0.5) {
    for (double y = 0.5; y < y1; y += 0.5) {
      leaks += escapingRays(leaky_caster, x, y);
      EXPECT_EQ(escapingRays(sealed_caster, x, y), 0) << "from " << x << ", " << y;
    }
  }
  EXPECT_GT(leaks, 1000);
  // The closing filled the gaps without thickening the walls: every occupied
  // cell lies on a wall line.
  const wheelchair_hw::OccupancyGrid& g = with.grid;
  for (int cy = 0; cy < g.height(); ++cy) {
    for (int cx = 0; cx < g.width(); ++cx) {
      if (g.at(cx, cy) != wheelchair_hw::OccupancyGrid::kOccupied) continue;
      const double x = g.centreX(cx) - 0.025, y = g.centreY(cy) - 0.025;
      const double d = std::min(std::min(std::fabs(x), std::fabs(x - x1)), std::min(std::fabs(y), std::fabs(y - y1)));
      EXPECT_LT(d, 1e-6) << g.centreX(cx) << ", " << g.centreY(cy);
    }
  }
}

TEST(BuildWorld, WritesAMapAndRefusesBadInput) {
  const std::string dir = tempDir();
  const std::string log = dir + "/tool_room.log.gz";
  writeGzip(log, roomLog());
  const std::string base = dir + "/tool_room";
  RunResult r = runBuildWorld("--log " + log + " --out " + base + " --resolution 0.1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"scans\": 25"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"wall_seconds\": "), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  wheelchair_hw::MapMetadata meta;
  const wheelchair_hw::OccupancyGrid g = wheelchair_hw::MapFile::load(base + ".yaml", &meta);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.1);
  EXPECT_GE(g.width() * 0.1, kRoomX1 + 2.0 - 1e-9);
  EXPECT_LE(g.width() * 0.1, kRoomX1 + 2.0 + 0.2 + 1e-9);
  ASSERT_TRUE(meta.has_start);
  EXPECT_NEAR(meta.start.x, 1.5, 1e-9);
  EXPECT_NEAR(meta.start.theta, 0.3, 1e-9);

  // Bad input: exit status 2, a message naming the culprit, nothing written.
  const std::string bad_log = dir + "/tool_bad.log";
  writeText(bad_log, "PARAM a b\n" + flaser({1, 2}, {0, 0, 0}, 1.0) + "FLASER 2 1 oops 0 0 0 0 0 0 1 h 1\n");
  const std::string bad_base = dir + "/tool_bad";
  struct Case {
    std::string args, fragment;
  };
  const std::vector<Case> cases = {
      {"--log " + bad_log + " --out " + bad_base, bad_log + ": line 3: FLASER: reading 1 is 'oops'"},
      {"--log " + dir + "/missing.log.gz --out " + bad_base, dir + "/missing.log.gz: cannot open"},
      {"--log " + log + " --out " + bad_base + " --bogus 1", "unknown argument '--bogus'"},
      {"--log " + log + " --out " + bad_base + " --resolution nan", "--resolution: 'nan' is not a finite number"},
      {"--log " + log + " --out " + bad_base + " --max-range -3", "--max-range: '-3'"},
      {"--log " + log + " --out " + dir + "/no/such/dir/x", "--out: directory"},
      {"--out " + bad_base, "--log is required"},
      {"--log " + log + " --out", "--out: missing value"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    r = runBuildWorld(c.args);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(exists(bad_base + ".yaml"));
    EXPECT_FALSE(exists(bad_base + ".pgm"));
  }
}

TEST(RadishWorlds, IntelWorldLoadsWithAPlausibleSizeAndStart) {
  if (std::string(RADISH_INTEL_LOG).empty()) GTEST_SKIP() << "radish_corrected_logs dataset not present";
  wheelchair_hw::MapMetadata meta;
  const wheelchair_hw::OccupancyGrid g = wheelchair_hw::MapFile::load(std::string(WORLDS_DIR) + "/intel.yaml", &meta);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.05);
  // The building is about 29 m x 29 m; beams through its windows and the
  // 1 m margin make the map about 41 m x 38 m.
  EXPECT_GT(g.width() * 0.05, 35.0);
  EXPECT_LT(g.width() * 0.05, 50.0);
  EXPECT_GT(g.height() * 0.05, 33.0);
  EXPECT_LT(g.height() * 0.05, 50.0);
  // The extent of 99 % of the occupied cells is the building's.
  std::vector<int> xs, ys;
  std::size_t free = 0;
  for (int cy = 0; cy < g.height(); ++cy) {
    for (int cx = 0; cx < g.width(); ++cx) {
      if (g.at(cx, cy) == wheelchair_hw::OccupancyGrid::kOccupied) {
        xs.push_back(cx);
        ys.push_back(cy);
      }
      free += g.at(cx, cy) == wheelchair_hw::OccupancyGrid::kFree ? 1 : 0;
    }
  }
  ASSERT_GT(xs.size(), 5000u);
  auto extent = [](std::vector<int> v) {
    std::sort(v.begin(), v.end());
    return (v[v.size() * 995 / 1000] - v[v.size() * 5 / 1000]) * 0.05;
  };
  EXPECT_GT(extent(xs), 25.0);
  EXPECT_LT(extent(xs), 35.0);
  EXPECT_GT(extent(ys), 25.0);
  EXPECT_LT(extent(ys), 35.0);
  EXPECT_GT(free * 0.05 * 0.05, 300.0);  // m^2 of floor

  // The start is the log's first pose, in free space with room for the chair.
  ASSERT_TRUE(meta.has_start);
  const CarmenLog log = CarmenLog::read(RADISH_INTEL_LOG);
  ASSERT_EQ(log.scans().size(), 910u);
  EXPECT_NEAR(meta.start.x, log.scans()[0].pose.x, 1e-6);
  EXPECT_NEAR(meta.start.y, log.scans()[0].pose.y, 1e-6);
  int cx = 0, cy = 0;
  ASSERT_TRUE(g.cellOf(meta.start.x, meta.start.y, cx, cy));
  EXPECT_EQ(g.at(cx, cy), wheelchair_hw::OccupancyGrid::kFree);
  const ObstacleGrid obstacles(g);
  EXPECT_GE(obstacles.clearance(meta.start.x, meta.start.y), 0.5);
  // From the start the simulated LiDAR sees walls all round.
  const RayCaster caster(obstacles);
  EXPECT_EQ(escapingRays(caster, meta.start.x, meta.start.y), 0);
}
