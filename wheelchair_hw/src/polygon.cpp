#include "wheelchair_hw/polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wheelchair_hw {

namespace {
double segmentDistance(double px, double py, const Point2D& a, const Point2D& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0.0 ? ((px - a.x) * dx + (py - a.y) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(px - (a.x + t * dx), py - (a.y + t * dy));
}
}  // namespace

double Polygon::perimeter() const {
  double total = 0.0;
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    const Point2D& a = vertices_[i];
    const Point2D& b = vertices_[(i + 1) % vertices_.size()];
    total += std::hypot(b.x - a.x, b.y - a.y);
  }
  return total;
}

double Polygon::signedArea() const {
  double twice = 0.0;
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    const Point2D& a = vertices_[i];
    const Point2D& b = vertices_[(i + 1) % vertices_.size()];
    twice += a.x * b.y - b.x * a.y;
  }
  return 0.5 * twice;
}

bool Polygon::contains(double x, double y) const {
  bool inside = false;
  for (std::size_t i = 0, j = vertices_.size() - 1; i < vertices_.size(); j = i++) {
    const Point2D& a = vertices_[i];
    const Point2D& b = vertices_[j];
    if ((a.y > y) != (b.y > y) && x < (b.x - a.x) * (y - a.y) / (b.y - a.y) + a.x) {
      inside = !inside;
    }
  }
  return inside;
}

double Polygon::distanceToBoundary(double x, double y) const {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    best = std::min(best, segmentDistance(x, y, vertices_[i], vertices_[(i + 1) % vertices_.size()]));
  }
  return best;
}

double Polygon::radiusAbout(double x, double y) const {
  double r = 0.0;
  for (const Point2D& v : vertices_) r = std::max(r, std::hypot(v.x - x, v.y - y));
  return r;
}

}  // namespace wheelchair_hw
