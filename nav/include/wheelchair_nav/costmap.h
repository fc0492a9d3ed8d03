#pragma once

#include <cstdint>
#include <vector>

#include "wheelchair_hw/occupancy_grid.h"
#include "wheelchair_hw/polygon.h"
#include "wheelchair_hw/pose2d.h"
#include "wheelchair_hw/scan.h"
#include "wheelchair_hw/wheelchair_model.h"

namespace wheelchair_nav {

// A costmap_2d-style grid: the SLAM map plus live obstacle marks from scans,
// inflated for the chair's footprint. Costs: 0 free .. 252 decaying with the
// distance to the nearest lethal cell, 253 inscribed, 254 lethal, 255 unknown.
// Cells share the map's geometry. Every mutator takes effect before it returns
// (the inflation is recomputed in the changed window only). Const queries may
// run in parallel; mutators may not.
class Costmap {
 public:
  static constexpr uint8_t kFree = 0;
  static constexpr uint8_t kMaxInflated = 252;
  static constexpr uint8_t kInscribed = 253;
  static constexpr uint8_t kLethal = 254;
  static constexpr uint8_t kUnknown = 255;

  // What unknown map cells (value < 0) become.
  enum class UnknownAs {
    kUnknown,  // cost 255, left to the planner; inscribed/lethal inflation still wins
    kLethal,   // obstacles, inflated like walls
    kCost,     // traversable at unknown_cost (or the inflation cost when higher)
  };

  struct Options {
    // Map values >= this (1..100) are lethal; lower known values are free.
    int occupied_threshold = 65;
    UnknownAs unknown_as = UnknownAs::kUnknown;
    // Cost of unknown cells with UnknownAs::kCost (0..252).
    int unknown_cost = 128;
    // Footprint in base_link; base_link's origin must lie inside it. Gives the
    // inscribed and circumscribed radii.
    wheelchair_hw::Polygon footprint = wheelchair_hw::WheelchairModel().footprint;
    // Costs decay out to this distance from a lethal cell (m). Cells within the
    // inscribed radius are always 253, even when this is smaller.
    double inflation_radius = 0.55;
    // The footprint's sides move in by this much (m) for the collision checks
    // and costs: a cell counts when the footprint touches it, and a SLAM map's
    // range noise thickens walls, so a door shows a cell or two narrower than
    // it is. Turns on the spot keep the whole footprint (wholeFootprintInCollision:
    // DrivablePath::turnFree, the controller's turns) (0: none).
    double side_slack_m = 0.0;
    // k in 252 * exp(-k * (d - inscribed_radius)) (1/m).
    double cost_scaling_factor = 3.0;
    // Scan returns farther than this from their sensor are not marked (m).
    double obstacle_range = 2.5;
    // Beams clear live marks up to this range (m); 0 turns ray clearing off.
    double raytrace_range = 3.0;
  };

  // Obstacle evidence in the map frame, seen from a sensor at `origin`.
  struct Observation {
    wheelchair_hw::Point2D origin;
    std::vector<wheelchair_hw::Point2D> hits;    // returns: marked lethal
    std::vector<wheelchair_hw::Point2D> misses;  // no-return beam ends: only clear
  };

  // Throws std::invalid_argument for an empty or malformed map or a bad option
  // (the message names it).
  explicit Costmap(const wheelchair_hw::OccupancyGrid& map) : Costmap(map, Options()) {}
  Costmap(const wheelchair_hw::OccupancyGrid& map, Options options);

  // A new SLAM map. Same geometry: only the changed cells are updated and the
  // live marks stay; other geometry: rebuilt, live marks dropped.
  void setMap(const wheelchair_hw::OccupancyGrid& map);

  // Live layer. Non-finite and off-map points are ignored.
  void clearScans();
  // Cells whose centres lie under the footprint at `pose` become free, map
  // and scan marks alike: the chair stands there, so a lethal or unknown cell
  // under it is a map or scan error (costmap_2d's footprint clearing). A chair
  // "in collision" with such cells could neither move nor turn. Lasts until a
  // setMap() with the cell still occupied. touched_too: also the cells the
  // footprint's edge only touches (which footprintInCollision counts), for a
  // chair that is stuck (recovering): a map error there traps it, though a
  // real wall there is one it touches. Returns how many changed.
  int clearFootprint(const wheelchair_hw::Pose2D& pose, bool touched_too = false);
  void markPoints(const std::vector<wheelchair_hw::Point2D>& points);
  // Clears along every beam (from origin to its end, the hit cell excluded),
  // then marks the hits. Throws std::invalid_argument for a non-finite origin.
  void addObservation(const Observation& observation);
  // Replace per update: clearScans() and marks all observations' hits, with
  // one inflation update.
  void replaceObservations(const std::vector<Observation>& observations);
  // A scan taken at `robot` (map frame) through its own mount: returns in
  // [min_range, max_range) are hits, +inf or longer ones misses at max_range,
  // NaN and too-short ones are dropped. Throws for a non-finite robot pose.
  static Observation observationFromScan(const wheelchair_hw::Pose2D& robot, const wheelchair_hw::Scan& scan);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  double originX() const { return origin_x_; }
  double originY() const { return origin_y_; }
  const Options& options() const { return options_; }
  // The footprint the checks use: options().footprint, its sides moved in by side_slack_m.
  const wheelchair_hw::Polygon& footprint() const { return footprint_; }
  double inscribedRadius() const { return inscribed_radius_; }
  double circumscribedRadius() const { return circumscribed_radius_; }

  bool inside(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width_ && cy < height_; }
  // False for points off the map or non-finite.
  bool worldToCell(double x, double y, int& cx, int& cy) const;
  // Centre of a cell.
  void cellToWorld(int cx, int cy, double& x, double& y) const;
  std::size_t index(int cx, int cy) const {
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(cx);
  }

  // Off-map cells and points are lethal.
  uint8_t cost(int cx, int cy) const { return inside(cx, cy) ? cost_[index(cx, cy)] : kLethal; }
  uint8_t costAt(double x, double y) const;
  // Row-major like the map (for publishing).
  const std::vector<uint8_t>& costs() const { return cost_; }
  // The costs as an occupancy grid for rviz: lethal 100, inscribed 99,
  // inflated 0..98, unknown -1.
  wheelchair_hw::OccupancyGrid toOccupancyGrid() const;
  // The map behind a grid that toOccupancyGrid() gave (lethal cells occupied,
  // unknown unknown, the rest free): a Costmap of it with the same options has
  // the same costs. So a costmap can travel as a nav_msgs/OccupancyGrid.
  static wheelchair_hw::OccupancyGrid mapFromCostGrid(const wheelchair_hw::OccupancyGrid& cost_grid);
  // Distance from a cell's centre to the nearest lethal cell's centre (m),
  // capped at maxObstacleDistance(); 0 off the map.
  double obstacleDistance(int cx, int cy) const;
  double maxObstacleDistance() const;

  // The footprint at `pose` covers every cell whose square it touches. In
  // collision when one of them is lethal or off the map, or the pose is not
  // finite. Fast: most poses are settled by the distance field alone.
  bool footprintInCollision(const wheelchair_hw::Pose2D& pose) const;
  // The same with options().footprint, no side slack: for turns on the spot,
  // where the corners sweep out (DrivablePath::turnFree).
  bool wholeFootprintInCollision(const wheelchair_hw::Pose2D& pose) const;
  // Highest cost under the footprint: 254 when in collision (as above), else
  // 255 when a covered cell is unknown, else the highest cost 0..253.
  uint8_t footprintCost(const wheelchair_hw::Pose2D& pose) const;

 private:
  struct Box {
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // inclusive; empty when x1 < x0
    bool empty() const { return x1 < x0; }
    void add(int cx, int cy);
    void add(const Box& other);
  };

  void checkOptions() const;
  void rebuild(const wheelchair_hw::OccupancyGrid& map);
  bool lethal(std::size_t i) const;
  // 0 free, 1 lethal, 2 unknown (not lethal): the cell's class for change tracking.
  int cellClass(int8_t map_value, uint8_t live) const;
  void setLive(int cx, int cy, uint8_t value);
  void clearRay(const wheelchair_hw::Point2D& from, const wheelchair_hw::Point2D& to, bool include_end);
  void applyObservation(const Observation& observation, bool marking);
  void refresh();
  uint8_t cellCost(std::size_t i) const;
  // Visits the cells under the footprint until visit(index) returns true;
  // true when stopped or the footprint leaves the map. kSkipClear: skips the
  // outline edges and rows that the distance field shows hold no lethal cell
  // (for a visit that looks for lethal cells only).
  template <bool kSkipClear, typename Visit>
  bool visitFootprint(const wheelchair_hw::Pose2D& pose, Visit&& visit) const {
    return visitFootprint<kSkipClear>(footprint_cells_, pose, visit);
  }
  template <bool kSkipClear, typename Visit>
  bool visitFootprint(const std::vector<wheelchair_hw::Point2D>& cells, const wheelchair_hw::Pose2D& pose,
                      Visit&& visit) const;
  // A footprint (vertices in cells, its radii in cells) touches a lethal cell or leaves the map.
  bool inCollision(const wheelchair_hw::Pose2D& pose, const std::vector<wheelchair_hw::Point2D>& cells,
                   double inscribed_cells, double circumscribed_cells) const;

  Options options_;
  wheelchair_hw::Polygon footprint_;  // checked (side slack applied)
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.05;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;

  std::vector<int8_t> map_;    // the SLAM map's values
  std::vector<uint8_t> live_;  // 1 where a scan marked an obstacle
  Box live_box_;               // bounds of the live marks
  Box pending_;                // cells whose class changed since the last refresh
  std::vector<int32_t> sq_dist_;  // squared cells to the nearest lethal cell, capped at cap_sq_
  std::vector<uint8_t> cost_;

  double inscribed_radius_ = 0.0;
  double circumscribed_radius_ = 0.0;
  int cap_cells_ = 0;  // the distance field is exact up to this many cells
  int32_t cap_sq_ = 0;
  std::vector<uint8_t> cost_by_sq_dist_;    // inflation cost for 0..cap_sq_
  std::vector<wheelchair_hw::Point2D> footprint_cells_;  // footprint vertices in cells
  double inscribed_cells_ = 0.0;
  double circumscribed_cells_ = 0.0;
  std::vector<wheelchair_hw::Point2D> whole_cells_;  // options().footprint's, for turns
  double whole_inscribed_cells_ = 0.0;
  double whole_circumscribed_cells_ = 0.0;

  // Scratch for refresh().
  std::vector<uint16_t> dt_column_;  // vertical distance in cells, capped
  std::vector<int64_t> dt_f_, dt_d_;
  std::vector<int> dt_v_;
  std::vector<double> dt_z_;
};

}  // namespace wheelchair_nav
