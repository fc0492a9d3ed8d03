#pragma once

#include <vector>

#include "wheelchair_hw/polygon.h"
#include "wheelchair_nav/frontier_search.h"

namespace wheelchair_nav {

// Exploration goals that failed: frontiers near one of them are skipped.
class FrontierBlacklist {
 public:
  struct Options {
    // A point within this distance of a blacklisted goal is blacklisted (m):
    // about the chair's half-width, so a frontier that only moved a little as
    // the map grew stays skipped.
    double radius = 0.5;
  };

  // Throws std::invalid_argument naming a bad option.
  FrontierBlacklist() : FrontierBlacklist(Options()) {}
  explicit FrontierBlacklist(Options options);

  // Throws std::invalid_argument for a non-finite goal.
  void add(const wheelchair_hw::Point2D& goal);
  void clear() { goals_.clear(); }
  bool empty() const { return goals_.empty(); }
  std::size_t size() const { return goals_.size(); }
  const std::vector<wheelchair_hw::Point2D>& goals() const { return goals_; }

  bool contains(const wheelchair_hw::Point2D& point) const;
  // Whether either of a frontier's goal candidates (centroid, nearest) is blacklisted.
  bool blocks(const FrontierSearch::Frontier& frontier) const;
  // The frontiers not blocked, in their order.
  std::vector<FrontierSearch::Frontier> filter(const std::vector<FrontierSearch::Frontier>& frontiers) const;

  const Options& options() const { return options_; }

 private:
  Options options_;
  std::vector<wheelchair_hw::Point2D> goals_;
};

}  // namespace wheelchair_nav
