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
#include "wheelchair_hw/json_object.h"
#include "wheelchair_sim/carmen_log.h"
#include "wheelchair_sim/log_world_builder.h"
#include "wheelchair_hw/map_file.h"
#include "wheelchair_hw/usage_error.h"

namespace {

constexpr int kBadInput = 2;
constexpr int kOutputError = 1;

using wheelchair_hw::UsageError;

void usage(std::ostream& out) {
  out << "usage: build_world --log FILE.log[.gz] --out BASE [--resolution M] [--max-range M]\n"
         "  Writes BASE.yaml and BASE.pgm (map_server trinary map) built by ray-tracing\n"
         "  the FLASER/ROBOTLASER1 scans of a CARMEN log at their logged (corrected) poses.\n"
         "  --resolution  cell size in metres (default 0.05)\n"
         "  --max-range   readings at or above this many metres count as no return (default 40)\n";
}

// JSON has no infinity: a non-finite number is written as null.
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
        options.resolution = UsageError::positiveNumber(arg, value);
      } else {
        options.max_range = UsageError::positiveNumber(arg, value);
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

  wheelchair_hw::MapMetadata meta;
  meta.has_start = true;
  meta.start = world.start;
  try {
    wheelchair_hw::MapFile::save(world.grid, out_base, &meta);
  } catch (const std::exception& e) {
    std::cerr << "build_world: " << e.what() << "\n";
    return kOutputError;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();

  const auto& g = world.grid;
  const double res = g.resolution();
  const char* const f = "%.10g";
  std::cout << wheelchair_hw::JsonObject()
                   .add("world", out_base)
                   .add("log", log_path)
                   .add("width", g.width())
                   .add("height", g.height())
                   .add("cells", static_cast<uint64_t>(g.width()) * static_cast<uint64_t>(g.height()))
                   .add("resolution", res, f)
                   .add("occupied", static_cast<uint64_t>(world.occupied_cells))
                   .add("free", static_cast<uint64_t>(world.free_cells))
                   .add("closed", static_cast<uint64_t>(world.closed_cells))
                   .add("bounds", {g.originX(), g.originY(), g.originX() + g.width() * res,
                                   g.originY() + g.height() * res}, f)
                   .add("size_m", {g.width() * res, g.height() * res}, f)
                   .add("scans", static_cast<uint64_t>(world.scans_used))
                   .add("beams_hit", static_cast<uint64_t>(world.beams_hit))
                   .add("beams_no_return", static_cast<uint64_t>(world.beams_no_return))
                   .add("beams_invalid", static_cast<uint64_t>(world.beams_invalid))
                   .add("start", {world.start.x, world.start.y, world.start.theta}, f)
                   .add("start_scan", static_cast<int64_t>(world.start_scan))
                   .add("start_clearance", world.start_clearance, f)
                   .add("read_seconds", read_seconds, f)
                   .add("trace_seconds", trace_seconds, f)
                   .add("wall_seconds", wall, f)
                   .str()
            << std::endl;
  return 0;
}
