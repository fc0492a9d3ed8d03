#pragma once

#include <cstdint>
#include <vector>

#include "slam_plugins/cell_index.h"
#include "slam_plugins/likelihood_field_map.h"
#include "wheelchair_hw/polygon.h"
#include "wheelchair_hw/pose2d.h"

namespace slam_plugins {

// Global scan-to-map matching by branch and bound over a window of
// (x, y, θ) (Hess et al. 2016, section V; the exhaustive baseline is
// Olson's correlative matcher). Scores are the mean over the scan's points
// of a per-cell score in [0, 1]; the search returns the pose with the best
// score on the grid's lattice (one cell, one angular step) if it reaches
// min_score, and is exact for that lattice: a subtree is skipped only when
// an upper bound of its score cannot beat the best found so far.
//
// The bounds come from a Grid: the score grid and its max-pyramid, level h
// holding for cell (x, y) the maximum over [x, x + 2^h) × [y, y + 2^h).
// Build it once per map (it is read-only afterwards and can be shared
// between threads).
class BranchAndBoundMatcher {
 public:
  struct Options {
    double linear_window = 3.0;   // m, half-width of the x and y search
    double angular_window = 0.35; // rad, half-width of the θ search
    // Angular step (rad); 0: the angle that moves the scan's farthest point
    // by one cell, capped below by min_angular_step.
    double angular_step = 0.0;
    double min_angular_step = 0.002;
    // Points farther than this from base_link do not set the automatic
    // angular step (m); 0: all do.
    double step_range = 0.0;
    double min_score = 0.55;
  };

  // A score grid with its max-pyramid, in the map's cell coordinates.
  class Grid {
   public:
    // Scores exp(-d² / 2σ²) of the distance d (m) from each cell to the
    // nearest occupied cell of `map`, over the distance field's tiles (the
    // occupancy's when cells at max_distance still score above zero), with
    // `levels` pyramid levels above the base (each level h costs about one
    // base grid of bytes).
    Grid(const LikelihoodFieldMap& map, double sigma, int levels);

    int levels() const { return static_cast<int>(level_.size()) - 1; }
    double resolution() const { return resolution_; }
    const CellIndex& origin() const { return origin_; }  // cell coordinates of base (0, 0)
    int width() const { return width_; }
    int height() const { return height_; }

    // Level h at base coordinates (x, y) relative to origin(); 0 outside.
    uint8_t at(int h, int x, int y) const {
      const Level& l = level_[static_cast<std::size_t>(h)];
      const unsigned ix = static_cast<unsigned>(x + l.pad), iy = static_cast<unsigned>(y + l.pad);
      if (ix >= static_cast<unsigned>(l.width) || iy >= static_cast<unsigned>(l.height)) return 0;
      return l.cells[static_cast<std::size_t>(iy) * l.width + ix];
    }
    std::size_t memoryBytes() const;

   private:
    friend class BranchAndBoundMatcher;
    struct Level {
      int pad = 0;  // 2^h - 1 cells before base (0, 0) in x and y
      int width = 0, height = 0;
      std::vector<uint8_t> cells;
    };
    double resolution_;
    CellIndex origin_;
    int width_ = 0, height_ = 0;
    std::vector<Level> level_;
  };

  struct Result {
    bool found = false;
    wheelchair_hw::Pose2D pose;  // in the map frame
    double score = 0.0;          // of `pose`, in [0, 1]
    uint64_t evaluated = 0;      // candidates scored
  };

  BranchAndBoundMatcher() : BranchAndBoundMatcher(Options()) {}
  explicit BranchAndBoundMatcher(const Options& options) : options_(options) {}
  const Options& options() const { return options_; }

  // The best pose of base_link in the window around `initial`; `points` are
  // the scan's returns in base_link.
  Result match(const Grid& grid, const std::vector<wheelchair_hw::Point2D>& points,
               const wheelchair_hw::Pose2D& initial) const;

  // Score of one pose (mean base-level score of the points' cells).
  static double score(const Grid& grid, const std::vector<wheelchair_hw::Point2D>& points,
                      const wheelchair_hw::Pose2D& pose);

 private:
  struct Candidate {
    int angle = 0;  // index into the rotated scans
    int ox = 0, oy = 0;  // offset in cells
    int score = 0;  // sum of the points' level values
  };
  struct Scratch {
    std::vector<int> cx, cy;  // rotated scans: angle k's point i at [k * n + i]
    std::size_t n = 0;        // points per scan
  };
  static int scoreAt(const Grid& grid, int level, const Scratch& s, const Candidate& c);
  // Depth-first over candidates sorted by descending score.
  static void branch(const Grid& grid, int level, Candidate* begin, Candidate* end, int window, const Scratch& s,
                     Candidate& best, uint64_t& evaluated);

  Options options_;
};

}  // namespace slam_plugins
