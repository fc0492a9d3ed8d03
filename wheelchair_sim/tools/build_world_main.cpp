// build_world: a map_server world (BASE.yaml + BASE.pgm) from the laser scans
// of a CARMEN log with corrected poses.
//
//   build_world --log FILE.log[.gz] --out BASE [--resolution 0.05] [--max-range M]
//
// Prints one JSON line with the map's size, cell counts, bounds, scans used
// and wall time. Bad input (unreadable or malformed log, bad argument) is a
// message on stderr naming the file and line or the argument, exit status 2;
// nothing is written then. Output errors exit with 1.
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_sim/carmen_log.h"
#include "wheelchair_sim/log_world_builder.h"
#include "wheelchair_sim/map_file.h"

namespace {

constexpr int kBadInput = 2;
constexpr int kOutputError = 1;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void usage(std::ostream& out) {
  out << "usage: build_world --log FILE.log[.gz] --out BASE [--resolution M] [--max-range M]\n"
         "  Writes BASE.yaml and BASE.pgm (map_server trinary map) built by ray-tracing\n"
         "  the FLASER/ROBOTLASER1 scans of a CARMEN log at their logged (corrected) poses.\n"
         "  --resolution  cell size in metres (default 0.05)\n"
         "  --max-range   readings at or above this many metres count as no return (default 40)\n";
}

double positiveNumber(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) || v <= 0.0) {
    throw UsageError(flag + ": '" + text + "' is not a finite number > 0");
  }
  return v;
}

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// JSON has no infinity: a non-finite number is written as null.
std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

int main(int argc, char** argv) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  std::string log_path, out_base;
  wheelchair_sim::LogWorldBuilder::Options options;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "-h" || arg == "--help") {
        usage(std::cout);
        return 0;
      }
      if (arg != "--log" && arg != "--out" && arg != "--resolution" && arg != "--max-range") {
        throw UsageError("unknown argument '" + arg + "'");
      }
      if (i + 1 >= argc) throw UsageError(arg + ": missing value");
      const std::string value = argv[++i];
      if (arg == "--log") {
        log_path = value;
      } else if (arg == "--out") {
        out_base = value;
      } else if (arg == "--resolution") {
        options.resolution = positiveNumber(arg, value);
      } else {
        options.max_range = positiveNumber(arg, value);
      }
    }
    if (log_path.empty()) throw UsageError("--log is required");
    if (out_base.empty() || out_base.back() == '/') throw UsageError("--out BASE is required (a file name without extension)");
    struct stat st;
    const std::string out_dir = directoryOf(out_base);
    if (::stat(out_dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
      throw UsageError("--out: directory '" + out_dir + "' does not exist");
    }
  } catch (const std::exception& e) {
    std::cerr << "build_world: " << e.what() << "\n";
    usage(std::cerr);
    return kBadInput;
  }

  wheelchair_sim::LogWorldBuilder::Result world;
  double read_seconds = 0.0, trace_seconds = 0.0;
  try {
    const wheelchair_sim::LogWorldBuilder builder(options);
    const wheelchair_sim::CarmenLog log = wheelchair_sim::CarmenLog::read(log_path);
    const auto t1 = Clock::now();
    read_seconds = std::chrono::duration<double>(t1 - t0).count();
    if (log.scans().empty()) {
      throw wheelchair_hw::ConfigError(log_path, "", "no FLASER or ROBOTLASER1 scans in " +
                                                         std::to_string(log.lineCount()) + " lines");
    }
    try {
      world = builder.build(log.scans());
    } catch (const std::exception& e) {
      throw wheelchair_hw::ConfigError(log_path, "", e.what());
    }
    trace_seconds = std::chrono::duration<double>(Clock::now() - t1).count();
    if (!world.has_start) throw wheelchair_hw::ConfigError(log_path, "", "no scan pose lies in free space");
  } catch (const std::exception& e) {
    std::cerr << "build_world: " << e.what() << "\n";
    return kBadInput;
  }

  wheelchair_sim::MapMetadata meta;
  meta.has_start = true;
  meta.start = world.start;
  try {
    wheelchair_sim::MapFile::save(world.grid, out_base, &meta);
  } catch (const std::exception& e) {
    std::cerr << "build_world: " << e.what() << "\n";
    return kOutputError;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();

  const auto& g = world.grid;
  const double res = g.resolution();
  std::cout << "{\"world\": " << jsonString(out_base) << ", \"log\": " << jsonString(log_path)
            << ", \"width\": " << g.width() << ", \"height\": " << g.height()
            << ", \"cells\": " << static_cast<std::size_t>(g.width()) * g.height()
            << ", \"resolution\": " << jsonNumber(res) << ", \"occupied\": " << world.occupied_cells
            << ", \"free\": " << world.free_cells << ", \"closed\": " << world.closed_cells
            << ", \"bounds\": [" << jsonNumber(g.originX()) << ", " << jsonNumber(g.originY()) << ", "
            << jsonNumber(g.originX() + g.width() * res) << ", " << jsonNumber(g.originY() + g.height() * res)
            << "], \"size_m\": [" << jsonNumber(g.width() * res) << ", " << jsonNumber(g.height() * res)
            << "], \"scans\": " << world.scans_used << ", \"beams_hit\": " << world.beams_hit
            << ", \"beams_no_return\": " << world.beams_no_return << ", \"beams_invalid\": " << world.beams_invalid
            << ", \"start\": [" << jsonNumber(world.start.x) << ", " << jsonNumber(world.start.y) << ", "
            << jsonNumber(world.start.theta) << "], \"start_scan\": " << world.start_scan
            << ", \"start_clearance\": " << jsonNumber(world.start_clearance)
            << ", \"read_seconds\": " << jsonNumber(read_seconds) << ", \"trace_seconds\": " << jsonNumber(trace_seconds)
            << ", \"wall_seconds\": " << jsonNumber(wall) << "}" << std::endl;
  return 0;
}
