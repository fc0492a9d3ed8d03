#include "wheelchair_sim/circuit.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "wheelchair_hw/config_reader.h"
#include "wheelchair_sim/cmd_vel_replay_circuit.h"
#include "wheelchair_sim/waypoint_circuit.h"

namespace wheelchair_sim {

using wheelchair_hw::ConfigError;
using wheelchair_hw::ConfigReader;
using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;

namespace {
LineFollower::Options followerOptions(const ConfigReader& r, const wheelchair_hw::WheelchairModel& model) {
  LineFollower::Options o;
  o.speed = r.number("speed", model.max_linear_velocity);
  o.turn_rate = r.number("turn_rate", model.max_angular_velocity);
  o.linear_acceleration = model.max_linear_acceleration;
  o.angular_acceleration = model.max_angular_acceleration;
  if (!(o.speed > 0.0 && o.speed <= model.max_linear_velocity + 1e-9)) {
    r.fail("speed", "must be in (0, " + std::to_string(model.max_linear_velocity) + "] m/s");
  }
  if (!(o.turn_rate > 0.0 && o.turn_rate <= model.max_angular_velocity + 1e-9)) {
    r.fail("turn_rate", "must be in (0, " + std::to_string(model.max_angular_velocity) + "] rad/s");
  }
  return o;
}

Point2D point(const ConfigReader& r, const std::string& key, Point2D fallback) {
  if (!r.has(key)) return fallback;
  const YAML::Node n = r.node()[key];
  if (!n.IsSequence() || n.size() != 2) r.fail(key, "expected [x, y]");
  Point2D p;
  try {
    p = {n[0].as<double>(), n[1].as<double>()};
  } catch (const YAML::Exception&) {
    r.fail(key, "expected [x, y] numbers");
  }
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) r.fail(key, "must be finite");
  return p;
}

bool startPose(const ConfigReader& r, Pose2D& pose) {
  if (!r.has("start")) return false;
  const YAML::Node n = r.node()["start"];
  if (!n.IsSequence() || n.size() != 3) r.fail("start", "expected [x, y, yaw]");
  try {
    pose = {n[0].as<double>(), n[1].as<double>(), n[2].as<double>()};
  } catch (const YAML::Exception&) {
    r.fail("start", "expected [x, y, yaw] numbers");
  }
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) r.fail("start", "must be finite");
  return true;
}

std::vector<CmdVelReplayCircuit::Entry> parseCommandLines(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file, "", "cannot open cmd_vel file");
  std::vector<CmdVelReplayCircuit::Entry> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    CmdVelReplayCircuit::Entry e;
    std::string extra;
    if (!(fields >> e.time >> e.command.linear >> e.command.angular) || (fields >> extra)) {
      throw ConfigError(file, "line " + std::to_string(number), "expected 'time linear angular'");
    }
    if (!std::isfinite(e.time) || !std::isfinite(e.command.linear) || !std::isfinite(e.command.angular)) {
      throw ConfigError(file, "line " + std::to_string(number), "values must be finite");
    }
    if (!out.empty() && e.time < out.back().time) {
      throw ConfigError(file, "line " + std::to_string(number), "time goes backwards");
    }
    out.push_back(e);
  }
  if (out.empty()) throw ConfigError(file, "", "no commands in file");
  return out;
}

std::unique_ptr<Circuit> fromYaml(const std::string& file, const wheelchair_hw::WheelchairModel& model) {
  ConfigReader r(file, ConfigReader::loadFile(file));
  const std::string type = r.text("type");
  try {
    if (type == "back_and_forth") {
      r.allowOnly({"type", "from", "to", "laps", "speed", "turn_rate"});
      const int laps = r.integer("laps", 1);
      if (laps < 1) r.fail("laps", "must be at least 1");
      const Point2D from = point(r, "from", {-6.0, 0.0}), to = point(r, "to", {6.0, 0.0});
      if (std::hypot(to.x - from.x, to.y - from.y) < 0.1) r.fail("to", "must be at least 0.1 m from 'from'");
      return WaypointCircuit::backAndForth(from, to, laps, followerOptions(r, model));
    }
    if (type == "waypoints") {
      r.allowOnly({"type", "name", "waypoints", "loops", "closed", "speed", "turn_rate", "time_limit"});
      std::vector<Point2D> points;
      for (const auto& p : r.points("waypoints")) points.push_back({p.first, p.second});
      if (points.size() < 2) r.fail("waypoints", "need at least two waypoints");
      for (std::size_t i = 0; i + 1 < points.size(); ++i) {
        if (std::hypot(points[i + 1].x - points[i].x, points[i + 1].y - points[i].y) < 1e-6) {
          r.fail("waypoints", "waypoints " + std::to_string(i) + " and " + std::to_string(i + 1) + " coincide");
        }
      }
      const int loops = r.integer("loops", 1);
      if (loops < 1) r.fail("loops", "must be at least 1");
      const double limit = r.number("time_limit", 0.0);
      if (limit < 0.0) r.fail("time_limit", "must be >= 0 (0: automatic)");
      return std::make_unique<WaypointCircuit>(r.text("name", "waypoints"), points, loops, r.boolean("closed", true),
                                               followerOptions(r, model), limit);
    }
    if (type == "cmd_vel_replay") {
      r.allowOnly({"type", "name", "start", "commands", "file", "hold_last"});
      Pose2D start;
      const bool has_start = startPose(r, start);
      std::vector<CmdVelReplayCircuit::Entry> entries;
      if (r.has("file") == r.has("commands")) r.fail("commands", "give either commands or file");
      if (r.has("file")) {
        std::string path = r.text("file");
        if (path[0] != '/') path = file.substr(0, file.find_last_of('/') + 1) + path;
        entries = parseCommandLines(path);
      } else {
        const YAML::Node list = r.node()["commands"];
        if (!list.IsSequence()) r.fail("commands", "expected a list of [time, linear, angular]");
        for (std::size_t i = 0; i < list.size(); ++i) {
          const std::string key = "commands[" + std::to_string(i) + "]";
          if (!list[i].IsSequence() || list[i].size() != 3) r.fail(key, "expected [time, linear, angular]");
          CmdVelReplayCircuit::Entry e;
          try {
            e = {list[i][0].as<double>(), {list[i][1].as<double>(), list[i][2].as<double>()}};
          } catch (const YAML::Exception&) {
            r.fail(key, "expected numbers");
          }
          if (!std::isfinite(e.time) || !std::isfinite(e.command.linear) || !std::isfinite(e.command.angular)) {
            r.fail(key, "values must be finite");
          }
          if (!entries.empty() && e.time < entries.back().time) r.fail(key, "time goes backwards");
          entries.push_back(e);
        }
        if (entries.empty()) r.fail("commands", "the list is empty");
      }
      const double hold = r.number("hold_last", 0.0);
      if (hold < 0.0) r.fail("hold_last", "must be >= 0");
      return std::make_unique<CmdVelReplayCircuit>(r.text("name", "cmd_vel_replay"), entries, has_start, start, hold);
    }
  } catch (const std::invalid_argument& e) {
    throw ConfigError(file, "", e.what());
  }
  r.fail("type", "unknown circuit type '" + type + "' (back_and_forth, waypoints, cmd_vel_replay)");
}
}  // namespace

std::unique_ptr<Circuit> Circuit::load(const std::string& name_or_path, const wheelchair_hw::WheelchairModel& model) {
  if (name_or_path == "back_and_forth") {
    LineFollower::Options o;
    o.speed = model.max_linear_velocity;
    o.turn_rate = model.max_angular_velocity;
    o.linear_acceleration = model.max_linear_acceleration;
    o.angular_acceleration = model.max_angular_acceleration;
    return WaypointCircuit::backAndForth({-6.0, 0.0}, {6.0, 0.0}, 1, o);
  }
  return fromYaml(name_or_path, model);
}

}  // namespace wheelchair_sim
