// sim_bench: the simulator's speed benchmark. Prints its measurements and, as
// the last stdout line, one JSON object:
//   {"rtf", "raycast_ratio_vs_mrpt", "max_range_diff_m", "peak_rss_mb", ...}
// rtf and peak_rss_mb come from sim_rtf run as a child process (the small-room
// circuit with one 360-beam, 20 m LiDAR at 10 Hz); the ray casting comparison
// runs here, side by side with MRPT's COccupancyGridMap2D::laserScanSimulator
// on the same grid, poses and beams.
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "wheelchair_hw/config_error.h"
#include "wheelchair_hw/json_object.h"
#include "wheelchair_sim/random.h"
#include "wheelchair_sim/ray_caster.h"
#include "wheelchair_sim/world_loader.h"

using namespace wheelchair_sim;

namespace {
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Extracts a number from a flat JSON line; NaN if the key is absent.
double jsonNumber(const std::string& line, const std::string& key) {
  const auto at = line.find("\"" + key + "\":");
  if (at == std::string::npos) return NAN;
  return std::atof(line.c_str() + at + key.size() + 3);
}

std::string siblingBinary(const char* argv0, const std::string& name) {
  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof(self) - 1);
  std::string path = n > 0 ? std::string(self, n) : std::string(argv0);
  return path.substr(0, path.find_last_of('/') + 1) + name;
}

// Reference: march in steps of 1/1000 cell; the first point inside an obstacle.
double exactRange(const ObstacleGrid& g, double x, double y, double dx, double dy, double max_range) {
  const double step = g.resolution() * 1e-3;
  for (double t = 0.0; t <= max_range; t += step) {
    const double px = x + t * dx, py = y + t * dy;
    const int cx = static_cast<int>(std::floor((px - g.originX()) / g.resolution()));
    const int cy = static_cast<int>(std::floor((py - g.originY()) / g.resolution()));
    if (!g.inside(cx, cy)) return INFINITY;
    if (g.occupied(cx, cy)) return t;
  }
  return INFINITY;
}

int usage() {
  std::cerr << "usage: sim_bench [--world W] [--poses N] [--rounds N] [--rtf-repeats N]\n";
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  std::string world_name = "small_room";
  int poses = 400, rounds = 5, rtf_repeats = 9;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage();
    if (a == "--world") {
      world_name = argv[++i];
    } else if (a == "--poses") {
      poses = std::atoi(argv[++i]);
    } else if (a == "--rounds") {
      rounds = std::atoi(argv[++i]);
    } else if (a == "--rtf-repeats") {
      rtf_repeats = std::atoi(argv[++i]);
    } else {
      return usage();
    }
    if (poses < 1 || rounds < 1 || rtf_repeats < 1) return usage();
  }
  try {
    // 1. Real-time factor and peak RSS of the simulator alone, in a child process.
    const std::string child = siblingBinary(argv[0], "sim_rtf") + " --world " + world_name +
                              " --repeats " + std::to_string(rtf_repeats);
    std::string child_line;
    {
      std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(child.c_str(), "r"), ::pclose);
      if (!pipe) throw std::runtime_error("cannot run " + child);
      std::array<char, 4096> buf{};
      while (std::fgets(buf.data(), buf.size(), pipe.get())) child_line = buf.data();
    }
    const double rtf = jsonNumber(child_line, "rtf");
    const double rss = jsonNumber(child_line, "peak_rss_mb");
    if (!std::isfinite(rtf)) throw std::runtime_error("sim_rtf failed: " + child);
    std::cout << "sim_rtf: " << child_line;

    // 2. Ray casting, ours vs MRPT, on the same grid.
    const std::shared_ptr<World> world = WorldLoader::load(world_name);
    const ObstacleGrid& grid = world->sliceAt(0.24);
    mrpt::maps::COccupancyGridMap2D mrpt_map(
        static_cast<float>(grid.originX()), static_cast<float>(grid.originX() + grid.width() * grid.resolution()),
        static_cast<float>(grid.originY()), static_cast<float>(grid.originY() + grid.height() * grid.resolution()),
        static_cast<float>(grid.resolution()));
    if (static_cast<int>(mrpt_map.getSizeX()) != grid.width() || static_cast<int>(mrpt_map.getSizeY()) != grid.height()) {
      throw std::runtime_error("MRPT grid size differs from ours");
    }
    for (int cy = 0; cy < grid.height(); ++cy) {
      for (int cx = 0; cx < grid.width(); ++cx) mrpt_map.setCell(cx, cy, grid.occupied(cx, cy) ? 0.0f : 1.0f);
    }

    // Random free poses with some clearance.
    Random random(2024);
    std::vector<std::array<double, 3>> pose_list;
    while (static_cast<int>(pose_list.size()) < poses) {
      const double x = random.uniform(grid.originX(), grid.originX() + grid.width() * grid.resolution());
      const double y = random.uniform(grid.originY(), grid.originY() + grid.height() * grid.resolution());
      if (grid.clearance(x, y) < 0.3) continue;
      pose_list.push_back({x, y, random.uniform(-M_PI, M_PI)});
    }
    const int beams = 360;
    const double max_range = 20.0, aperture = 2.0 * M_PI;
    const double step = aperture / (beams - 1);  // MRPT's spacing
    std::vector<double> base_x(beams), base_y(beams), dir_x(beams), dir_y(beams), ours(beams);
    for (int b = 0; b < beams; ++b) {
      base_x[b] = std::cos(-0.5 * aperture + b * step);
      base_y[b] = std::sin(-0.5 * aperture + b * step);
    }
    const RayCaster caster(grid);
    mrpt::obs::CObservation2DRangeScan scan;
    scan.aperture = static_cast<float>(aperture);
    scan.rightToLeft = true;
    // MRPT marches at most maxRange / resolution steps of RAYTRACE_STEP_SIZE_IN_CELL_UNITS
    // cells each, so it reaches max_range only when given max_range / step.
    const double default_step = mrpt::maps::COccupancyGridMap2D::RAYTRACE_STEP_SIZE_IN_CELL_UNITS;
    auto setMrptStep = [&](double step_cells) {
      mrpt::maps::COccupancyGridMap2D::RAYTRACE_STEP_SIZE_IN_CELL_UNITS = step_cells;
      scan.maxRange = static_cast<float>(max_range / step_cells);
    };
    setMrptStep(default_step);

    std::vector<double> ours_s, mrpt_s;
    double sink = 0.0;
    for (int r = 0; r < rounds; ++r) {
      const auto t0 = Clock::now();
      for (const auto& p : pose_list) {
        const double c = std::cos(p[2]), s = std::sin(p[2]);
        for (int b = 0; b < beams; ++b) {
          dir_x[b] = c * base_x[b] - s * base_y[b];
          dir_y[b] = s * base_x[b] + c * base_y[b];
        }
        caster.castFan(p[0], p[1], dir_x.data(), dir_y.data(), beams, max_range, ours.data());
        sink += ours[beams / 2];
      }
      const auto t1 = Clock::now();
      for (const auto& p : pose_list) {
        mrpt_map.laserScanSimulator(scan, mrpt::poses::CPose2D(p[0], p[1], p[2]), 0.6f, beams);
        sink += scan.getScanRange(beams / 2);
      }
      const auto t2 = Clock::now();
      ours_s.push_back(seconds(t0, t1));
      mrpt_s.push_back(seconds(t1, t2));
    }
    std::vector<double> ratios;
    for (int r = 0; r < rounds; ++r) ratios.push_back(mrpt_s[r] / ours_s[r]);
    const double ratio = median(ratios);
    const double rays = static_cast<double>(poses) * beams;

    // Agreement, beam by beam. MRPT marches in steps of 0.8 cell by default and
    // so can slip past the corner of a cell at grazing angles; with a fine step
    // it samples the ray densely enough to be a reference.
    struct Agreement {
      double max_diff = 0.0, sum_diff = 0.0;
      long both = 0, only_ours = 0, only_mrpt = 0;
      long beyond_cell = 0;            // beams differing by more than one cell
      double ours_exact_error = 0.0;   // on those beams: ours vs an exact fine march
      std::vector<double> diffs;
    };
    auto compare = [&](double step_cells) {
      setMrptStep(step_cells);
      Agreement a;
      for (const auto& p : pose_list) {
      const double c = std::cos(p[2]), s = std::sin(p[2]);
      for (int b = 0; b < beams; ++b) {
        dir_x[b] = c * base_x[b] - s * base_y[b];
        dir_y[b] = s * base_x[b] + c * base_y[b];
      }
      caster.castFan(p[0], p[1], dir_x.data(), dir_y.data(), beams, max_range, ours.data());
      mrpt_map.laserScanSimulator(scan, mrpt::poses::CPose2D(p[0], p[1], p[2]), 0.6f, beams);
      for (int b = 0; b < beams; ++b) {
        const bool ours_hit = std::isfinite(ours[b]);
        const bool mrpt_hit = scan.getScanRangeValidity(b);
        if (ours_hit && mrpt_hit) {
          const double d = std::fabs(ours[b] - scan.getScanRange(b));
          a.max_diff = std::max(a.max_diff, d);
          a.sum_diff += d;
          a.diffs.push_back(d);
          ++a.both;
          if (d > grid.resolution()) {
            ++a.beyond_cell;
            const double exact = exactRange(grid, p[0], p[1], dir_x[b], dir_y[b], max_range);
            a.ours_exact_error = std::max(a.ours_exact_error, std::fabs(exact - ours[b]));
          }
        } else if (ours_hit) {
          ++a.only_ours;
        } else if (mrpt_hit) {
          ++a.only_mrpt;
        }
      }
      }
      return a;
    };
    Agreement coarse = compare(default_step);
    setMrptStep(default_step);
    std::sort(coarse.diffs.begin(), coarse.diffs.end());
    auto quantile = [&](double q) {
      return coarse.diffs.empty() ? 0.0 : coarse.diffs[static_cast<std::size_t>(q * (coarse.diffs.size() - 1))];
    };
    std::printf("agreement with MRPT (its default %.2f cell step): %ld beams hit in both; |diff| mean %.4f m, "
                "p99 %.4f m, p99.9 %.4f m, max %.4f m (cell %.3f m); %ld beams (%.3f%%) differ by more than a cell, "
                "where ours is within %.4f m of an exact 1/1000-cell march (MRPT's 0.8-cell steps slip past cell "
                "corners); hit only ours %ld, only MRPT %ld\n",
                default_step, coarse.both, coarse.both ? coarse.sum_diff / coarse.both : 0.0, quantile(0.99),
                quantile(0.999), coarse.max_diff, grid.resolution(), coarse.beyond_cell,
                100.0 * coarse.beyond_cell / std::max<long>(1, coarse.both), coarse.ours_exact_error,
                coarse.only_ours, coarse.only_mrpt);
    std::printf("raycast: %d poses x %d beams, %d rounds; ours %.1f Mrays/s, MRPT %.1f Mrays/s (medians)\n", poses,
                beams, rounds, rays / median(ours_s) / 1e6, rays / median(mrpt_s) / 1e6);
    std::cout << wheelchair_hw::JsonObject()
                     .add("rtf", rtf, "%.1f")
                     .add("raycast_ratio_vs_mrpt", ratio, "%.2f")
                     .add("max_range_diff_m", coarse.max_diff, "%.4f")
                     .add("peak_rss_mb", rss, "%.1f")
                     .add("world", world_name)
                     .add("ours_mrays_per_s", rays / median(ours_s) / 1e6, "%.2f")
                     .add("mrpt_mrays_per_s", rays / median(mrpt_s) / 1e6, "%.2f")
                     .add("beams_compared", static_cast<int64_t>(coarse.both))
                     .add("range_diff_p999_m", quantile(0.999), "%.4f")
                     .add("beams_beyond_one_cell", static_cast<int64_t>(coarse.beyond_cell))
                     .add("ours_vs_exact_on_those_m", coarse.ours_exact_error, "%.4f")
                     .add("cell_m", grid.resolution(), "%.3f")
                     .add("checksum", sink, "%.1f")
                     .str()
              << std::endl;
  } catch (const wheelchair_hw::ConfigError& e) {
    std::cerr << "sim_bench: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sim_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
