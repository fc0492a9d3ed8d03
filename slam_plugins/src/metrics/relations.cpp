#include "slam_plugins/relations.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "wheelchair_hw/atomic_file.h"
#include "wheelchair_hw/config_error.h"

namespace slam_plugins {

using wheelchair_hw::ConfigError;

Relation Relation::timeOrdered() const {
  if (!reversed()) return *this;
  Relation r = *this;
  r.t1 = t2;
  r.t2 = t1;
  r.motion = motion.inverse();
  return r;
}

namespace {

const char* const kFieldNames[8] = {"timestamp1", "timestamp2", "x", "y", "z", "roll", "pitch", "yaw"};

}  // namespace

std::vector<Relation> RelationsFile::parse(const std::string& text, const std::string& name) {
  std::vector<Relation> out;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = "line " + std::to_string(number);
    std::istringstream fields(line);
    std::vector<std::string> tokens;
    std::string token;
    while (fields >> token) tokens.push_back(token);
    if (tokens.size() != 8) {
      throw ConfigError(name, where,
                        "expected 8 fields 'timestamp1 timestamp2 x y z roll pitch yaw', got " +
                            std::to_string(tokens.size()));
    }
    double v[8];
    for (int i = 0; i < 8; ++i) {
      const char* begin = tokens[i].c_str();
      char* end = nullptr;
      errno = 0;
      v[i] = std::strtod(begin, &end);
      if (end == begin || *end != '\0') {
        throw ConfigError(name, where, std::string("field ") + kFieldNames[i] + " '" + tokens[i] + "' is not a number");
      }
      if (!std::isfinite(v[i])) {
        throw ConfigError(name, where, std::string("field ") + kFieldNames[i] + " is not finite ('" + tokens[i] + "')");
      }
    }
    Relation r;
    r.t1 = v[0];
    r.t2 = v[1];
    r.motion = wheelchair_hw::Pose2D(v[2], v[3], wheelchair_hw::normalizeAngle(v[7]));
    r.line = number;
    out.push_back(r);
  }
  return out;
}

std::vector<Relation> RelationsFile::read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "cannot open relations file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

std::string RelationsFile::format(const std::vector<Relation>& relations) {
  std::string out;
  out.reserve(relations.size() * 80);
  char line[256];
  for (const Relation& r : relations) {
    std::snprintf(line, sizeof(line), "%.6f %.6f %.9g %.9g 0 0 0 %.9g\n", r.t1, r.t2, r.motion.x, r.motion.y,
                  r.motion.theta);
    out += line;
  }
  return out;
}

void RelationsFile::write(const std::string& path, const std::vector<Relation>& relations) {
  wheelchair_hw::AtomicFile::write(path, format(relations));
}

}  // namespace slam_plugins
