#include "wheelchair_sim/carmen_log.h"

#include <zlib.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <memory>
#include <string_view>

#include "wheelchair_hw/config_error.h"

namespace wheelchair_sim {

using wheelchair_hw::ConfigError;

namespace {

// More beams than any laser has: a count above this is a corrupt line.
constexpr long kMaxReadings = 100000;

struct GzCloser {
  void operator()(gzFile_s* f) const { gzclose(f); }
};

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

// Parses one laser message line; every failure names the line.
class LineParser {
 public:
  LineParser(const std::string& file, int line, const std::vector<std::string_view>& fields)
      : file_(file), line_(line), fields_(fields) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw ConfigError(file_, "line " + std::to_string(line_), std::string(fields_[0]) + ": " + what);
  }

  void needFields(std::size_t count, const std::string& why) const {
    if (fields_.size() < count) {
      fail("expected at least " + std::to_string(count) + " fields" + why + ", got " +
           std::to_string(fields_.size()));
    }
  }

  // A finite number; `what` names the field in the message.
  double number(std::size_t i, const std::string& what) const {
    if (i >= fields_.size()) fail("missing " + what);
    const std::string_view f = fields_[i];
    double v = 0.0;
    const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
    if (r.ec != std::errc() || r.ptr != f.data() + f.size()) {
      fail(what + " is '" + std::string(f) + "', not a number");
    }
    if (!std::isfinite(v)) fail(what + " is '" + std::string(f) + "', not a finite number");
    return v;
  }

  // A count in [0, kMaxReadings].
  std::size_t count(std::size_t i, const std::string& what) const {
    if (i >= fields_.size()) fail("missing " + what);
    const std::string_view f = fields_[i];
    long v = -1;
    const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
    if (r.ec != std::errc() || r.ptr != f.data() + f.size() || v < 0 || v > kMaxReadings) {
      fail(what + " is '" + std::string(f) + "', not an integer in [0, " + std::to_string(kMaxReadings) + "]");
    }
    return static_cast<std::size_t>(v);
  }

  void ranges(std::size_t first, std::size_t n, std::vector<float>& out) const {
    out.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double r = number(first + k, "reading " + std::to_string(k));
      if (r < 0.0) fail("reading " + std::to_string(k) + " is negative (" + std::string(fields_[first + k]) + ")");
      out[k] = static_cast<float>(r);
    }
  }

  wheelchair_hw::Pose2D pose(std::size_t first, const std::string& what) const {
    return {number(first, what + " x"), number(first + 1, what + " y"), number(first + 2, what + " theta")};
  }

  // After the required fields only the host name and the logger timestamp may follow.
  void trailing(std::size_t required) const {
    if (fields_.size() > required + 2) {
      fail("expected at most " + std::to_string(required + 2) + " fields, got " + std::to_string(fields_.size()) +
           " (wrong reading count?)");
    }
    if (fields_.size() == required + 2) number(required + 1, "logger timestamp");
  }

 private:
  const std::string& file_;
  int line_;
  const std::vector<std::string_view>& fields_;
};

CarmenLog::Scan parseFlaser(const LineParser& p, int line) {
  CarmenLog::Scan s;
  s.line = line;
  p.needFields(2, "");
  const std::size_t n = p.count(1, "number of readings");
  if (n < 2) p.fail("needs at least 2 readings, got " + std::to_string(n));
  const std::size_t required = 2 + n + 7;  // keyword, n, ranges, 2 poses, ipc timestamp
  p.needFields(required, " for " + std::to_string(n) + " readings");
  p.ranges(2, n, s.ranges);
  s.pose = p.pose(2 + n, "pose");
  s.odom = p.pose(5 + n, "odometry");
  s.stamp = p.number(8 + n, "ipc timestamp");
  p.trailing(required);
  // See the header: beam 0 at -90 degrees, pi / n apart for an even n.
  s.angle_min = -M_PI / 2.0;
  s.angle_increment = M_PI / static_cast<double>(n % 2 == 0 ? n : n - 1);
  return s;
}

CarmenLog::Scan parseRobotLaser(const LineParser& p, int line) {
  CarmenLog::Scan s;
  s.line = line;
  p.needFields(9, "");
  s.angle_min = p.number(2, "start angle");
  p.number(3, "field of view");
  s.angle_increment = p.number(4, "angular resolution");
  if (!(s.angle_increment > 0.0)) p.fail("angular resolution must be > 0");
  const std::size_t n = p.count(8, "number of readings");
  if (n < 1) p.fail("needs at least 1 reading");
  p.ranges(9, n, s.ranges);
  const std::size_t m = p.count(9 + n, "number of remissions");
  const std::size_t pose_at = 10 + n + m;
  const std::size_t required = pose_at + 3 + 3 + 5 + 1;
  p.needFields(required, " for " + std::to_string(n) + " readings and " + std::to_string(m) + " remissions");
  for (std::size_t k = 0; k < m; ++k) p.number(10 + n + k, "remission " + std::to_string(k));
  s.pose = p.pose(pose_at, "laser pose");
  // The robot pose stands in for odometry: ROBOTLASER1 has no separate one.
  s.odom = p.pose(pose_at + 3, "robot pose");
  for (std::size_t k = 0; k < 5; ++k) p.number(pose_at + 6 + k, "velocity/safety field " + std::to_string(k));
  s.stamp = p.number(pose_at + 11, "ipc timestamp");
  p.trailing(required);
  return s;
}

}  // namespace

CarmenLog CarmenLog::read(const std::string& path) {
  CarmenLog log;
  log.path_ = path;
  errno = 0;
  std::unique_ptr<gzFile_s, GzCloser> file(gzopen(path.c_str(), "rb"));
  if (!file) {
    throw ConfigError(path, "", std::string("cannot open: ") + (errno ? std::strerror(errno) : "out of memory"));
  }
  gzbuffer(file.get(), 1 << 17);

  std::vector<Scan> flaser, robot_laser;
  std::string line;
  std::vector<char> buffer(1 << 16);
  int number = 0;
  bool eof = false;
  while (!eof) {
    // One whole line, however long (gzgets stops at the buffer's end).
    // A line without its newline is the last one, or the end of what a
    // damaged file yields: then zlib holds the error.
    line.clear();
    while (true) {
      const bool got = gzgets(file.get(), buffer.data(), static_cast<int>(buffer.size())) != nullptr;
      if (got) line += buffer.data();
      if (got && !line.empty() && line.back() == '\n') break;
      if (!got || gzeof(file.get())) {
        int err = Z_OK;
        const char* msg = gzerror(file.get(), &err);
        if (err != Z_OK) {
          const std::string why = err == Z_ERRNO ? std::strerror(errno) : std::string(msg ? msg : "");
          throw ConfigError(path, "line " + std::to_string(number + 1), "read error: " + why);
        }
        if (!got) {
          eof = true;
          break;
        }
      }
    }
    if (eof && line.empty()) break;
    ++number;
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    const std::vector<std::string_view> fields = splitFields(line);
    if (fields.empty() || fields[0][0] == '#') {
      ++log.skipped_;
      continue;
    }
    const LineParser parser(path, number, fields);
    if (fields[0] == "FLASER") {
      flaser.push_back(parseFlaser(parser, number));
    } else if (fields[0] == "ROBOTLASER1") {
      robot_laser.push_back(parseRobotLaser(parser, number));
    } else {
      ++log.skipped_;
    }
  }
  log.lines_ = number;
  if (!flaser.empty()) {
    log.scans_ = std::move(flaser);
    log.skipped_ += static_cast<int>(robot_laser.size());
  } else {
    log.scans_ = std::move(robot_laser);
  }
  return log;
}

}  // namespace wheelchair_sim
