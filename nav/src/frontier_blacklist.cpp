#include "wheelchair_nav/frontier_blacklist.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace wheelchair_nav {

using wheelchair_hw::Point2D;

FrontierBlacklist::FrontierBlacklist(Options options) : options_(options) {
  if (!(options_.radius >= 0.0) || !std::isfinite(options_.radius)) {
    std::ostringstream s;
    s << "FrontierBlacklist: option radius must be finite and >= 0 (got " << options_.radius << ")";
    throw std::invalid_argument(s.str());
  }
}

void FrontierBlacklist::add(const Point2D& goal) {
  if (!std::isfinite(goal.x) || !std::isfinite(goal.y)) {
    throw std::invalid_argument("FrontierBlacklist: goal is not finite");
  }
  goals_.push_back(goal);
}

bool FrontierBlacklist::contains(const Point2D& point) const {
  const double r2 = options_.radius * options_.radius;
  for (const Point2D& g : goals_) {
    const double dx = point.x - g.x, dy = point.y - g.y;
    if (dx * dx + dy * dy <= r2) return true;
  }
  return false;
}

bool FrontierBlacklist::blocks(const FrontierSearch::Frontier& frontier) const {
  return contains(frontier.centroid) || contains(frontier.nearest);
}

std::vector<FrontierSearch::Frontier> FrontierBlacklist::filter(
    const std::vector<FrontierSearch::Frontier>& frontiers) const {
  std::vector<FrontierSearch::Frontier> kept;
  for (const auto& f : frontiers) {
    if (!blocks(f)) kept.push_back(f);
  }
  return kept;
}

}  // namespace wheelchair_nav
