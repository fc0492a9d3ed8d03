// nav_core_bench: footprint checks per second and grid planning time on a
// synthetic 400 x 400 (20 m) floor at 0.05 m with the default chair. Prints a
// summary and, last, one JSON line.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <random>
#include <vector>

#include "wheelchair_hw/json_object.h"
#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_nav/costmap.h"
#include "wheelchair_nav/grid_planner.h"

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Pose2D;
using wheelchair_nav::Costmap;
using wheelchair_nav::GridPlanner;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void fillRect(OccupancyGrid& g, int x0, int y0, int x1, int y1, int8_t value) {
  for (int y = std::max(0, y0); y <= std::min(g.height() - 1, y1); ++y) {
    for (int x = std::max(0, x0); x <= std::min(g.width() - 1, x1); ++x) g.set(x, y, value);
  }
}

// Rooms: outer walls, a 4 x 4 grid of walls with doors, and scattered furniture.
OccupancyGrid floorPlan() {
  OccupancyGrid g(400, 400, 0.05, 0.0, 0.0, OccupancyGrid::kFree);
  fillRect(g, 0, 0, 399, 2, OccupancyGrid::kOccupied);
  fillRect(g, 0, 397, 399, 399, OccupancyGrid::kOccupied);
  fillRect(g, 0, 0, 2, 399, OccupancyGrid::kOccupied);
  fillRect(g, 397, 0, 399, 399, OccupancyGrid::kOccupied);
  for (int k = 1; k < 4; ++k) {
    const int c = k * 100;
    fillRect(g, c - 1, 0, c + 1, 399, OccupancyGrid::kOccupied);
    fillRect(g, 0, c - 1, 399, c + 1, OccupancyGrid::kOccupied);
    for (int r = 0; r < 4; ++r) {
      const int door = r * 100 + 30 + 10 * k;  // 1.2 m doors
      fillRect(g, c - 1, door, c + 1, door + 23, OccupancyGrid::kFree);
      fillRect(g, door, c - 1, door + 23, c + 1, OccupancyGrid::kFree);
    }
  }
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> pos(5, 390), size(2, 12);
  for (int k = 0; k < 60; ++k) {
    const int x = pos(rng), y = pos(rng);
    fillRect(g, x, y, x + size(rng), y + size(rng), OccupancyGrid::kOccupied);
  }
  fillRect(g, 5, 5, 40, 40, OccupancyGrid::kFree);      // start room corner
  fillRect(g, 355, 355, 394, 394, OccupancyGrid::kFree);  // goal corner
  return g;
}

}  // namespace

int main() {
  try {
    const OccupancyGrid grid = floorPlan();
    double t = now();
    Costmap costmap(grid);
    const double build_ms = (now() - t) * 1e3;

    // Footprint checks at random poses over the whole floor, and at poses near
    // obstacles where the distance field cannot decide and the polygon is rastered.
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> xy(0.5, 19.5), theta(-M_PI, M_PI);
    std::vector<Pose2D> poses(200000), near;
    for (Pose2D& p : poses) p = Pose2D(xy(rng), xy(rng), theta(rng));
    while (near.size() < 50000) {
      const Pose2D p(xy(rng), xy(rng), theta(rng));
      int cx, cy;
      costmap.worldToCell(p.x, p.y, cx, cy);
      const double d = costmap.obstacleDistance(cx, cy);
      if (d > costmap.inscribedRadius() && d < costmap.circumscribedRadius() + 0.05) near.push_back(p);
    }
    auto rate = [&](const std::vector<Pose2D>& set, bool cost, long& hits) {
      std::vector<double> rates;
      for (int round = 0; round < 5; ++round) {
        hits = 0;
        const double t0 = now();
        for (const Pose2D& p : set) {
          hits += cost ? (costmap.footprintCost(p) == Costmap::kLethal) : costmap.footprintInCollision(p);
        }
        rates.push_back(set.size() / (now() - t0));
      }
      return median(rates);
    };
    long hits_random = 0, hits_near = 0, hits_cost = 0;
    const double checks_random = rate(poses, false, hits_random);
    const double checks_near = rate(near, false, hits_near);
    const double cost_near = rate(near, true, hits_cost);

    // One scan update: 360 beams from the middle of a room, replacing the last.
    std::vector<Costmap::Observation> scan(1);
    scan[0].origin = {7.5, 7.5};
    for (int k = 0; k < 360; ++k) {
      const double a = k * M_PI / 180.0, r = 1.0 + 0.5 * std::sin(3 * a);
      scan[0].hits.push_back({7.5 + r * std::cos(a), 7.5 + r * std::sin(a)});
    }
    std::vector<double> scan_ms;
    for (int round = 0; round < 21; ++round) {
      scan[0].origin.x = 7.5 + 0.01 * (round % 2);
      const double t0 = now();
      costmap.replaceObservations(scan);
      scan_ms.push_back((now() - t0) * 1e3);
    }
    costmap.clearScans();

    // Corner to corner through the doors.
    const Pose2D start(1.0, 1.0, 0.0), goal(19.0, 19.0, 0.0);
    GridPlanner::Options o;
    GridPlanner::Result astar, dijkstra;
    std::vector<double> astar_ms, dijkstra_ms;
    for (int round = 0; round < 5; ++round) {
      o.algorithm = GridPlanner::Algorithm::kAStar;
      astar = GridPlanner(o).plan(costmap, start, goal);
      astar_ms.push_back(astar.time_s * 1e3);
      o.algorithm = GridPlanner::Algorithm::kDijkstra;
      dijkstra = GridPlanner(o).plan(costmap, start, goal);
      dijkstra_ms.push_back(dijkstra.time_s * 1e3);
    }
    if (!astar.ok || !dijkstra.ok) {
      std::cerr << "nav_core_bench: planning failed: " << astar.reason << " / " << dijkstra.reason << "\n";
      return 1;
    }

    std::printf("costmap 400x400 at 0.05 m: built in %.1f ms; scan update (360 beams) %.2f ms\n", build_ms,
                median(scan_ms));
    std::printf("footprint checks: %.0f/s at random poses (%.1f%% in collision), %.0f/s near obstacles "
                "(rastered), footprintCost %.0f/s near obstacles\n",
                checks_random, 100.0 * hits_random / poses.size(), checks_near, cost_near);
    std::printf("A*: %.2f ms, %d cells expanded; Dijkstra: %.2f ms, %d expanded; path %.2f m (cost %.3f vs %.3f)\n",
                median(astar_ms), astar.expanded, median(dijkstra_ms), dijkstra.expanded, astar.length_m, astar.cost,
                dijkstra.cost);
    std::cout << wheelchair_hw::JsonObject()
                     .add("footprint_checks_per_s", checks_random, "%.0f")
                     .add("footprint_checks_per_s_near_obstacles", checks_near, "%.0f")
                     .add("footprint_cost_per_s_near_obstacles", cost_near, "%.0f")
                     .add("astar_plan_ms", median(astar_ms), "%.2f")
                     .add("astar_expanded", astar.expanded)
                     .add("dijkstra_plan_ms", median(dijkstra_ms), "%.2f")
                     .add("dijkstra_expanded", dijkstra.expanded)
                     .add("path_length_m", astar.length_m, "%.2f")
                     .add("costmap_build_ms", build_ms, "%.2f")
                     .add("scan_update_ms", median(scan_ms), "%.3f")
                     .add("grid", "400x400@0.05")
                     .add("checksum", static_cast<int64_t>(hits_random + hits_near + hits_cost))
                     .str()
              << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "nav_core_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
